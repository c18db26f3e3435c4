// The nominal MPC's constraint rows: a known stance gives known force bounds, friction and ZMP rows.
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"
#include "mpc_fixtures.hpp"
#include "zimp/controller/gait.hpp"
#include "zimp/controller/srbd_mpc.hpp"

namespace zimp::controller {
namespace {

MpcParams params() {
  MpcParams m = test::reference_mpc_params();
  m.mu = 0.5;
  m.fz_min = 5;
  m.fz_max = 250;
  m.zmp_margin = 0.04;
  m.mass = 24.64;
  return m;
}

// Feet at the corners of a 0.48 m x 0.268 m rectangle, FR, FL, RR, RL.
Feet rectangle() { return {Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)}; }

Eigen::VectorXd vertical(const std::array<double, 4>& fz) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
  for (int i = 0; i < 4; ++i) u[3 * i + 2] = fz[static_cast<std::size_t>(i)];
  return u;
}

TEST(SrbdRows, SwingFootForceIsFixedAtZeroAndStanceFeetBounded) {
  Eigen::VectorXd lo, hi;
  srbd_force_bounds(params(), {true, false, true, true}, lo, hi);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(lo[3 + j], 0.0);  // FL swings
    EXPECT_EQ(hi[3 + j], 0.0);
  }
  EXPECT_EQ(lo[2], 5.0);
  EXPECT_EQ(hi[2], 250.0);
  EXPECT_NEAR(lo[0], -125.0 / std::sqrt(2.0), 1e-12);  // the pyramid inscribed in the mu = 0.5 cone
  EXPECT_NEAR(hi[1], 125.0 / std::sqrt(2.0), 1e-12);
}

TEST(SrbdRows, FrictionPyramidHasFourRowsPerStanceFoot) {
  const LinearRows r = srbd_friction_rows(params(), {true, false, true, true});
  ASSERT_EQ(r.rows(), 12);
  // fx - (mu / sqrt 2) fz <= 0 on FR: a force at the pyramid's edge is exactly on the row, and the
  // pyramid's corner (fx = fy at the edge) is on the cone |f_xy| = mu fz.
  Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
  const double edge = 0.5 * 100 / std::sqrt(2.0);
  u.segment<3>(0) << edge, edge, 100;
  EXPECT_NEAR((r.cu.row(0) * u)(0), 0.0, 1e-12);
  EXPECT_NEAR((r.cu.row(2) * u)(0), 0.0, 1e-12);
  EXPECT_NEAR(u.segment<2>(0).norm(), 0.5 * 100, 1e-12);
  EXPECT_EQ(r.upper[0], 0.0);
  u[0] = edge + 1;  // outside the pyramid
  EXPECT_GT((r.cu.row(0) * u)(0), 0.0);
  EXPECT_TRUE(r.cx.isZero());
}

TEST(SrbdRows, ZmpRowsOfATriangleAreTheMarginMinusTheRequiredMargin) {
  const MpcParams m = params();
  const Contacts contact{true, false, true, true};  // FL swings: triangle FR, RR, RL
  const double fz_total = m.mass * kGravity;
  const LinearRows rows = srbd_zmp_rows(m, contact, rectangle(), fz_total);
  ASSERT_EQ(rows.rows(), 3);
  EXPECT_TRUE((rows.lower.array() == 0).all());
  // All the weight on RR: the ZMP is at that corner; the two edges through it are 0.04 short and
  // the opposite edge (FR-RL diagonal) is 2 area / |FR - RL| - 0.04 away.
  const Eigen::VectorXd on_rr = vertical({0, 0, fz_total, 0});
  const Eigen::VectorXd v = rows.cu * on_rr;
  const double diagonal = 0.48 * 0.268 / std::hypot(0.48, 0.268);
  std::vector<double> values(v.data(), v.data() + 3);
  std::sort(values.begin(), values.end());
  EXPECT_NEAR(values[0], -0.04, 1e-12);
  EXPECT_NEAR(values[1], -0.04, 1e-12);
  EXPECT_NEAR(values[2], diagonal - 0.04, 1e-12);
  // For any force set carrying the expected total, the smallest row is the ZMP's margin minus 0.04.
  const Eigen::VectorXd spread = vertical({0.2 * fz_total, 0, 0.5 * fz_total, 0.3 * fz_total});
  const Vec2 zmp = center_of_pressure(spread, contact, rectangle());
  EXPECT_NEAR((rows.cu * spread).minCoeff(), zmp_margin(zmp, contact, rectangle()) - 0.04, 1e-12);
  EXPECT_NEAR(zmp.x(), 0.2 * 0.24 - 0.8 * 0.24, 1e-12);
}

// The rows' own back-off: the plan keeps the ZMP zmp_margin + zmp_backoff inside, so the rows
// of the same forces are the back-off lower, and a ZMP exactly at the checked margin is infeasible.
TEST(SrbdRows, BackoffMovesEveryZmpRowInward) {
  MpcParams m = params();
  const Contacts contact{true, false, true, true};
  const double fz_total = m.mass * kGravity;
  const Eigen::VectorXd spread = vertical({0.2 * fz_total, 0, 0.5 * fz_total, 0.3 * fz_total});
  const Eigen::VectorXd without = srbd_zmp_rows(m, contact, rectangle(), fz_total).cu * spread;
  m.zmp_backoff = 0.015;
  const LinearRows rows = srbd_zmp_rows(m, contact, rectangle(), fz_total);
  const Eigen::VectorXd with = rows.cu * spread;
  ASSERT_EQ(with.size(), 3);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(with[r], without[r] - 0.015, 1e-12);
  const Vec2 zmp = center_of_pressure(spread, contact, rectangle());
  EXPECT_NEAR(with.minCoeff(), zmp_margin(zmp, contact, rectangle()) - 0.04 - 0.015, 1e-12);
  // All the weight on RR (margin 0 at that corner): every row through it is short by both.
  std::vector<double> corner;
  const Eigen::VectorXd on_rr = rows.cu * vertical({0, 0, fz_total, 0});
  for (int r = 0; r < 3; ++r) corner.push_back(on_rr[r]);
  std::sort(corner.begin(), corner.end());
  EXPECT_NEAR(corner[0], -0.055, 1e-12);
  EXPECT_NEAR(corner[1], -0.055, 1e-12);
}

// A gait with two-leg phases (duty 0.7) gets the rows at zmp_row_margin_two_leg instead of
// zmp_margin + zmp_backoff; duty 0.8 and standing keep the sum.
TEST(SrbdRows, AGaitWithTwoLegPhasesHasItsOwnRowMargin) {
  GaitParams gait{GaitType::BackDiagonalCrawl, 0.5, 0.7, 0.08};
  EXPECT_TRUE(has_two_leg_phases(gait));
  gait.duty_factor = 0.8;
  EXPECT_FALSE(has_two_leg_phases(gait));
  gait.duty_factor = 0.75;  // the swings touch, never overlap
  EXPECT_FALSE(has_two_leg_phases(gait));
  EXPECT_FALSE(has_two_leg_phases(GaitParams{GaitType::Stand, 0.0, 0.0, 0.0}));

  MpcParams m = params();
  m.zmp_backoff = 0.01;
  m.zmp_row_margin_two_leg = 0.0;
  const Contacts contact{true, false, true, true};
  const double fz_total = m.mass * kGravity;
  const Eigen::VectorXd spread = vertical({0.2 * fz_total, 0, 0.5 * fz_total, 0.3 * fz_total});
  const Eigen::VectorXd four_feet_gait = srbd_zmp_rows(m, contact, rectangle(), fz_total).cu * spread;
  m.two_leg_phases = true;
  const Eigen::VectorXd two_leg_gait = srbd_zmp_rows(m, contact, rectangle(), fz_total).cu * spread;
  ASSERT_EQ(two_leg_gait.size(), 3);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(two_leg_gait[r], four_feet_gait[r] + 0.05, 1e-12);
  const Vec2 zmp = center_of_pressure(spread, contact, rectangle());
  EXPECT_NEAR(two_leg_gait.minCoeff(), zmp_margin(zmp, contact, rectangle()), 1e-12);
  // A config without the key (recorded before it) keeps the sum, bit for bit.
  m.zmp_row_margin_two_leg.reset();
  const Eigen::VectorXd unset = srbd_zmp_rows(m, contact, rectangle(), fz_total).cu * spread;
  for (int r = 0; r < 3; ++r) EXPECT_EQ(unset[r], four_feet_gait[r]);
}

// The stock configs read the gait: duty 0.7 sets two_leg_phases, duty 0.8 does not.
TEST(SrbdRows, TheStockConfigKnowsWhetherItsGaitHasTwoLegPhases) {
  EXPECT_TRUE(test::stock_controller("gait_back_diagonal_crawl_df07.yaml").mpc.two_leg_phases);
  EXPECT_FALSE(test::stock_controller("gait_back_diagonal_crawl_df08.yaml").mpc.two_leg_phases);
  EXPECT_EQ(test::stock_controller().mpc.zmp_row_margin_two_leg, 0.0);
}

TEST(SrbdRows, TwoFootSupportKeepsTheZmpAwayFromTheSegmentEnds) {
  const MpcParams m = params();
  const Contacts contact{true, false, false, true};  // duty 0.7 overlap: FR and RL carry
  const double fz_total = 200;
  const LinearRows rows = srbd_zmp_rows(m, contact, rectangle(), fz_total);
  ASSERT_EQ(rows.rows(), 2);
  const double half = 0.5 * std::hypot(0.48, 0.268);
  const Eigen::VectorXd even = vertical({100, 0, 0, 100});
  EXPECT_NEAR((rows.cu * even)(0), half - 0.04, 1e-12);
  EXPECT_NEAR((rows.cu * even)(1), half - 0.04, 1e-12);
  EXPECT_EQ(srbd_zmp_rows(m, {true, false, false, false}, rectangle(), fz_total).rows(), 0);
}

TEST(SrbdRows, ProblemCarriesTheDisturbanceAndGravityInTheAffineTerm) {
  MpcParams m = params();
  m.dt = 0.05;
  SrbdStage st;
  st.feet = rectangle();
  st.reference.position = Vec3(0, 0, 0.35);
  st.com_linearisation = Vec3(0, 0, 0.35);
  Disturbance d;
  d.force = Vec3(0, 0, -34.3);  // arm and payload hanging on the front
  d.torque = Vec3(0, 8.6, 0);
  const MpcProblem p = build_srbd_problem(m, SrbdState{Vec3(0, 0, 0.35), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, {st, st}, d);
  ASSERT_EQ(p.horizon(), 2);
  EXPECT_TRUE(validate_problem(p).empty());
  // Velocity after dt with no force: gravity plus the disturbance over the robot's mass.
  EXPECT_NEAR(p.stages[0].c[8], (-kGravity - 34.3 / m.mass) * 0.05, 1e-12);
  EXPECT_NEAR(p.stages[0].c[10], 8.6 / m.inertia.y() * 0.05, 1e-12);
  // Expected normal force includes the disturbance, so ZMP slack is in metres.
  EXPECT_NEAR(expected_normal_force(m, d), m.mass * kGravity + 34.3, 1e-12);
  // The moment arm of FR's vertical force about the CoM pitches the body: -x * fz / Iyy.
  EXPECT_NEAR(p.stages[0].b(10, 2), -0.24 / m.inertia.y() * 0.05, 1e-12);
}

}  // namespace
}  // namespace zimp::controller
