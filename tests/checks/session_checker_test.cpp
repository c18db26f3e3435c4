// The invariants on hand-built message sequences with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "session_builder.hpp"
#include "zimp/checks/scenario_params.hpp"
#include "zimp/checks/session_checker.hpp"
#include "zimp/checks/system_model.hpp"
#include "zimp/core/arm_model.hpp"

namespace zimp::checks {
namespace {

using test::kTick_us;
using test::standing_state;
using test::still_truth;

CheckParams params() {
  CheckParams p;
  p.robot = test::test_robot();
  p.arm = test::test_arm();
  p.payload_kg = 2.0;
  p.thresholds.window_start_s = 0.0;  // these sessions are shorter than the default settling second
  return p;
}

const Invariant& invariant(const Verdict& v, const std::string& name) {
  for (const Invariant& i : v.invariants) {
    if (i.name == name) return i;
  }
  throw std::runtime_error("no invariant " + name);
}

// The CoM walks forward 1 mm a tick from 0.10 m behind the front edge: the margin is
// 0.10 - 0.001 k, below 0.04 m from tick 61 on.
TEST(SessionChecker, ZmpCrossingTheMarginAtKnownTicks) {
  CheckParams p = params();
  p.record_series = true;
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  for (int k = 0; k < 100; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    c.consume(still_truth(s.utime, k, front - 0.10 + 0.001 * k));
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.state_ticks, 100);
  EXPECT_EQ(v.metrics.zmp_ticks, 100);
  EXPECT_EQ(v.metrics.violation_ticks, 39);
  EXPECT_DOUBLE_EQ(v.metrics.violation_percent, 39.0);
  EXPECT_NEAR(v.metrics.min_margin_m, 0.001, 1e-9);
  EXPECT_EQ(v.metrics.zmp_source, "sim_truth");
  ASSERT_EQ(c.series().ticks.size(), 100u);
  EXPECT_GE(c.series().ticks[60].margin, 0.04 - 1e-12);
  EXPECT_LT(c.series().ticks[61].margin, 0.04);
  EXPECT_FALSE(invariant(v, "violation_percent").pass);  // 39 % > 10 %
  EXPECT_TRUE(invariant(v, "min_margin_m").pass);
  EXPECT_FALSE(v.pass);
  EXPECT_FALSE(v.metrics.fell);
}

// A bridge's log in the simulator: the estimated base has drifted 0.3 m in x and 0.1 m in y
// from the true one. The check moves the estimate's feet onto the truth's frame by the CoM, so
// the margins are those of the true base (without: the support polygon 0.3 m off the ZMP).
TEST(SessionChecker, AnEstimatedBaseIsMovedOntoTheTruthByTheCoM) {
  CheckParams p = params();
  SessionChecker on_truth(p), on_estimate(p);
  for (int k = 0; k < 50; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    const MassPoint com = kinematic_system(p.robot, p.arm, p.payload_kg, s, arm_nominal_q(p.arm));
    // The true CoM where the true state's kinematics put it, accelerating more each
    // tick to the left: the ZMP moves toward the right feet.
    sim_truth_t t = still_truth(s.utime, k, com.com.x(), com.com.y());
    t.com_position[2] = com.com.z();
    t.com_acceleration[1] = 0.05 * k;
    aliengo_state_t drifted = s;
    drifted.base_source = aliengo_state_t::BASE_FROM_ESTIMATOR;
    drifted.base_position[0] += 0.3;
    drifted.base_position[1] -= 0.1;
    on_truth.consume(s);
    on_truth.consume(t);
    on_estimate.consume(drifted);
    on_estimate.consume(t);
  }
  const Verdict a = on_truth.finish(), b = on_estimate.finish();
  EXPECT_NEAR(b.metrics.min_margin_m, a.metrics.min_margin_m, 1e-9);
  EXPECT_NEAR(b.metrics.mean_margin_m, a.metrics.mean_margin_m, 1e-9);
  EXPECT_EQ(b.metrics.violation_ticks, a.metrics.violation_ticks);
  EXPECT_LT(a.metrics.min_margin_m, a.metrics.mean_margin_m - 0.01);  // the margins vary over the ticks
  EXPECT_GT(a.metrics.min_margin_m, 0.0);
  EXPECT_EQ(b.metrics.zmp_source, "sim_truth, the estimated base moved onto it by the CoM");
}

// A truth message logged just after its state still belongs to that tick.
TEST(SessionChecker, TruthAfterItsStateIsMatchedToIt) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  for (int k = 0; k < 10; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    // Truth first on even ticks, after the state on odd ones; only tick 5 sits near the edge.
    const sim_truth_t t = still_truth(s.utime, k, k == 5 ? front - 0.01 : front - 0.2);
    if (k % 2 == 0) c.consume(t);
    c.consume(s);
    if (k % 2 == 1) c.consume(t);
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.violation_ticks, 1);
  EXPECT_NEAR(v.metrics.min_margin_m, 0.01, 1e-9);
}

TEST(SessionChecker, ExternalForceMovesTheZmp) {
  // A 30 N push along +x at the end-effector, h above the ground, on 30 kg: the ZMP moves by
  // h * 30 / (30 g), toward +x.
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  const aliengo_state_t s = standing_state(p.robot, 0);
  sim_truth_t t = still_truth(s.utime, 0, front - 0.10);
  t.ee_force[0] = 30.0;
  c.consume(t);
  c.consume(s);
  const Verdict v = c.finish();
  const double h = t.ee_position[2] - foot_contact_points(p.robot, s)[0].z();
  EXPECT_NEAR(v.metrics.min_margin_m, 0.10 - h * 30.0 / (30.0 * kGravity), 1e-9);
}

// An end-effector reference from tick 100 (0.2 s) on; the truth's end-effector 1 cm off it in y,
// and 3 cm off in z for the first 2 s of it (the settling the checks leave out) and at one tick
// after: RMS and max per axis over the ticks from 2 s after the reference started.
TEST(SessionChecker, EndEffectorTrackingErrorPerAxisAfterTheReferenceSettles) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  const Vec3 ref(0.6, 0.0, 0.4);
  for (int k = 0; k < 1600; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k >= 100) c.consume(test::ee_reference_teleop(s.utime, k, ref));
    sim_truth_t t = still_truth(s.utime, k, front - 0.10);
    const bool settling = k < 100 + 1000;
    t.ee_position[0] = ref.x();
    t.ee_position[1] = ref.y() + 0.01;
    t.ee_position[2] = ref.z() + (settling || k == 1300 ? 0.03 : 0.0);
    c.consume(s);
    c.consume(t);
  }
  const Verdict v = c.finish();
  ASSERT_TRUE(v.metrics.eef_rms_error_m);
  ASSERT_TRUE(v.metrics.eef_max_error_m);
  // Ticks 1100-1599 are evaluated: 500 ticks, one of them 3 cm off in z.
  EXPECT_NEAR((*v.metrics.eef_rms_error_m)[0], 0.0, 1e-12);
  EXPECT_NEAR((*v.metrics.eef_rms_error_m)[1], 0.01, 1e-9);
  EXPECT_NEAR((*v.metrics.eef_rms_error_m)[2], 0.03 / std::sqrt(500.0), 1e-9);
  EXPECT_NEAR((*v.metrics.eef_max_error_m)[2], 0.03, 1e-9);
  EXPECT_TRUE(to_json(v)["metrics"]["eef_rms_error_m"].is_array());
  // Without a reference: absent.
  SessionChecker none(p);
  for (int k = 0; k < 10; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    none.consume(s);
    none.consume(still_truth(s.utime, k, front - 0.10));
  }
  const Verdict n = none.finish();
  EXPECT_FALSE(n.metrics.eef_rms_error_m);
  EXPECT_TRUE(to_json(n)["metrics"]["eef_rms_error_m"].is_null());
}

// A hardware log (no SIM_TRUTH): the end-effector is the base pose and the arm's encoders through
// its kinematics. The base stands level at the standing height, the arm 0.05 rad off its nominal
// yaw; the reference is the nominal end-effector: the error is the kinematics' difference.
TEST(SessionChecker, EndEffectorTrackingOnHardwareFromTheEncoders) {
  CheckParams p = params();
  SessionChecker c(p);
  const Vec3 q = arm_nominal_q(p.arm) + Vec3(0.05, 0, 0);
  const Vec3 base(0, 0, p.robot.standing_height);
  const Vec3 ref = base + arm_forward_kinematics(p.arm, arm_nominal_q(p.arm)).end_effector;
  const Vec3 ee = base + arm_forward_kinematics(p.arm, q).end_effector;
  for (int k = 0; k < 1200; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    arm_state_t a{};
    a.utime = s.utime;
    a.seq = k;
    for (int j = 0; j < 3; ++j) a.q[j] = q[j];
    c.consume(a);
    c.consume(test::ee_reference_teleop(s.utime, k, ref));
    c.consume(s);
  }
  const Verdict v = c.finish();
  ASSERT_TRUE(v.metrics.eef_rms_error_m);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR((*v.metrics.eef_rms_error_m)[j], std::abs(ee[j] - ref[j]), 1e-9) << j;
  EXPECT_GT((*v.metrics.eef_rms_error_m)[1], 0.01);  // 0.05 rad of yaw moves it sideways
}

// Violations over all ticks and over three- and four-foot support only: the same walk toward the
// front edge, with one foot (RR, away from that edge) up on ticks 0-19 and two feet (RR, RL) on ticks
// 80-99, so that the two-foot ticks (all violations: the ZMP off a segment) count in the first share only.
TEST(SessionChecker, ViolationShareOverThreeAndFourFeet) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  for (int k = 0; k < 100; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k < 20) s.foot_contact[2] = 0;
    if (k >= 80) s.foot_contact[2] = s.foot_contact[3] = 0;
    c.consume(s);
    c.consume(still_truth(s.utime, k, front - 0.10 + 0.001 * k));
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.three_four_feet_ticks, 80);
  ASSERT_TRUE(v.metrics.violation_percent_three_four_feet);
  // Ticks 61-79 are under 0.04 m with three or four feet (the triangle FR, FL, RL keeps the front
  // edge); ticks 80-99 stand on the front pair with the ZMP behind it: violations in the first share.
  EXPECT_NEAR(*v.metrics.violation_percent_three_four_feet, 100.0 * 19 / 80, 1e-9);
  EXPECT_NEAR(v.metrics.violation_percent, 39.0, 1e-9);
}

// Two 0.2 s pulses of 30 N at the end-effector and a 0.5 s push that is no pulse: the base is rolled
// 0.1 rad during the first and 50 ticks after it, during the second only.
TEST(SessionChecker, RecoveryTimeAfterEachPulse) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  const auto in = [](int k, int from, int ticks) { return k >= from && k < from + ticks; };
  for (int k = 0; k < 1200; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    const bool rolled = in(k, 50, 150) || in(k, 400, 100);  // 0.1 rad, ticks 50-199 and 400-499
    if (rolled) {
      s.base_orientation[0] = std::cos(0.05);
      s.base_orientation[1] = std::sin(0.05);
    }
    sim_truth_t t = still_truth(s.utime, k, front - 0.15);
    if (in(k, 50, 100) || in(k, 400, 100) || in(k, 700, 250)) t.ee_force[0] = 30.0;
    c.consume(t);
    c.consume(s);
  }
  const Verdict v = c.finish();
  // Pulses end at ticks 150 and 500; the push of 250 ticks (0.5 s) is not one.
  ASSERT_EQ(v.metrics.pulse_end_s.size(), 2u);
  EXPECT_NEAR(v.metrics.pulse_end_s[0], 150 * 0.002, 1e-9);
  EXPECT_NEAR(v.metrics.pulse_end_s[1], 500 * 0.002, 1e-9);
  ASSERT_EQ(v.metrics.pulse_recovery_s.size(), 2u);
  EXPECT_NEAR(v.metrics.pulse_recovery_s[0], 50 * 0.002, 1e-9);  // level again at tick 200
  EXPECT_NEAR(v.metrics.pulse_recovery_s[1], 0.0, 1e-9);         // level at tick 500 already
  ASSERT_TRUE(v.metrics.max_pulse_recovery_s);
  EXPECT_NEAR(*v.metrics.max_pulse_recovery_s, 0.1, 1e-9);
}

TEST(SessionChecker, KnownFallByTilt) {
  CheckParams p = params();
  SessionChecker c(p);
  for (int k = 0; k < 50; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k >= 30) {  // rolled by 60 degrees from tick 30
      s.base_orientation[0] = std::cos(M_PI / 6);
      s.base_orientation[1] = std::sin(M_PI / 6);
    }
    c.consume(s);
    c.consume(still_truth(s.utime, k, 0.0));
  }
  const Verdict v = c.finish();
  EXPECT_TRUE(v.metrics.fell);
  ASSERT_TRUE(v.metrics.fall_time_s);
  EXPECT_NEAR(*v.metrics.fall_time_s, 30 * 0.002, 1e-9);
  EXPECT_NEAR(v.metrics.max_tilt_deg, 60.0, 1e-6);
  EXPECT_FALSE(invariant(v, "fell").pass);
  EXPECT_EQ(v.metrics.state_ticks, 30);  // the stability metrics stop at the fall
  EXPECT_DOUBLE_EQ(v.metrics.rms_roll_deg, 0.0);
}

TEST(SessionChecker, KnownFallByHeight) {
  // Lying pose from tick 20: the base is about 0.11 m above the feet, below the 0.15 m bound.
  CheckParams p = params();
  SessionChecker c(p);
  for (int k = 0; k < 40; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k >= 20) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        s.q[3 * leg + 1] = 1.21;
        s.q[3 * leg + 2] = -2.794;
      }
    }
    c.consume(s);
  }
  const Verdict v = c.finish();
  EXPECT_TRUE(v.metrics.fell);
  EXPECT_NEAR(*v.metrics.fall_time_s, 20 * 0.002, 1e-9);
  EXPECT_LT(v.metrics.min_base_height_m, 0.15);
  EXPECT_EQ(v.metrics.zmp_source, "kinematics+imu");
}

TEST(SessionChecker, KnownStateGap) {
  // Ticks 50..54 are missing: one gap of 6 ticks (12 ms > 10 ms) and 5 dropped sequence numbers.
  CheckParams p = params();
  SessionChecker c(p);
  for (int k = 0; k < 100; ++k) {
    if (k >= 50 && k < 55) continue;
    c.consume(standing_state(p.robot, k));
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.state_gaps, 1);
  EXPECT_NEAR(v.metrics.max_state_gap_s, 0.012, 1e-12);
  EXPECT_EQ(v.metrics.state_seq_dropped, 5);
  EXPECT_EQ(v.metrics.state_ticks, 95);
  EXPECT_FALSE(invariant(v, "state_gaps").pass);
}

TEST(SessionChecker, OutOfOrderStatesAreCountedNotEvaluatedAsGaps) {
  CheckParams p = params();
  SessionChecker c(p);
  for (int k : {0, 1, 2, 1, 3, 4}) c.consume(standing_state(p.robot, k));
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.state_out_of_order, 1);
  EXPECT_EQ(v.metrics.state_gaps, 0);
  EXPECT_FALSE(invariant(v, "state_out_of_order").pass);
}

TEST(SessionChecker, PeakEffortIsTheLargestTicksAndTheMeanAllTicks) {
  CheckParams p = params();
  SessionChecker c(p);
  // Five ticks on a plan of effort 5 N (FR pushes 3-4-0), five on one of 10 N (6-8-0).
  for (int k = 0; k < 10; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    const Vec3 fr = k < 5 ? Vec3(3, 4, 50) : Vec3(6, 8, 50);
    if (k % 5 == 0) c.consume(test::plan_at(s.utime, k / 5, {fr, Vec3(0, 0, 50), Vec3(0, 0, 50), Vec3(0, 0, 50)}, 0.1, s.utime, 0.005));
  }
  const Verdict v = c.finish();
  ASSERT_TRUE(v.metrics.peak_grf_effort_n);
  EXPECT_NEAR(*v.metrics.peak_grf_effort_n, 10.0, 1e-9);
  EXPECT_NEAR(*v.metrics.grf_effort_n, 7.5, 1e-9);
}

TEST(SessionChecker, CommandedForcesEffortFrictionAndDeadlines) {
  CheckParams p = params();
  SessionChecker c(p);
  // Node 0: FR pushes 3-4-0 (|f_xy| = 5) on 50 N; FL 0-0-50; RR outside the cone (40 > 0.6 * 50);
  // RL pulls (-1 N). Effort = 5 + 0 + 40 + 0 = 45 N at every tick.
  const std::array<Vec3, kNumLegs> grf = {Vec3(3, 4, 50), Vec3(0, 0, 50), Vec3(40, 0, 50), Vec3(0, 0, -1)};
  for (int k = 0; k < 10; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    // One plan per 5 ticks; the second took 30 ms (> 20 ms deadline).
    if (k % 5 == 0) c.consume(test::plan_at(s.utime, k / 5, grf, 0.1, s.utime, k == 5 ? 0.03 : 0.005));
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.plans, 2);
  ASSERT_TRUE(v.metrics.grf_effort_n);
  EXPECT_NEAR(*v.metrics.grf_effort_n, 45.0 + 0.0, 1e-9);
  EXPECT_EQ(v.metrics.friction_cone_violations, 2);
  EXPECT_EQ(v.metrics.unilateral_violations, 2);
  EXPECT_EQ(v.metrics.deadline_misses, 1);
  EXPECT_DOUBLE_EQ(*v.metrics.deadline_miss_percent, 50.0);
  EXPECT_FALSE(invariant(v, "friction_cone_violations").pass);
  EXPECT_FALSE(invariant(v, "deadline_miss_percent").pass);
}

TEST(SessionChecker, ControllerDisagreementAndObserverError) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  const std::array<Vec3, kNumLegs> grf = {Vec3(0, 0, 70), Vec3(0, 0, 70), Vec3(0, 0, 70), Vec3(0, 0, 70)};
  for (int k = 0; k < 4; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    c.consume(still_truth(s.utime, k, front - 0.10));  // true margin 0.10
    wrench_t w{};
    w.utime = s.utime;
    w.force[1] = 3.0;  // the observer sees 3 N where there is none
    c.consume(w);
    // The plan believes 0.13 m (logged after the next state, as a slow solver would).
    if (k == 1) c.consume(test::plan_at(s.utime + 100, 0, grf, 0.13, s.utime - kTick_us));
  }
  const Verdict v = c.finish();
  ASSERT_TRUE(v.metrics.controller_margin_disagreement_m);
  EXPECT_NEAR(*v.metrics.controller_margin_disagreement_m, 0.03, 1e-9);
  ASSERT_TRUE(v.metrics.observer_rms_error_n);
  EXPECT_NEAR(*v.metrics.observer_rms_error_n, 3.0, 1e-9);
  EXPECT_TRUE(invariant(v, "controller_margin_disagreement_m").pass);  // 0.03 <= 0.05
}

// The controller's own numbers are not trusted: a plan that believes 0.10 m more than the
// margin recomputed at the state it names fails the verdict, and the verdict says which invariant.
TEST(SessionChecker, AControllerThatMisjudgesItsMarginFailsByName) {
  CheckParams p = params();
  SessionChecker c(p);
  const double front = test::standing_front_x(p.robot);
  const std::array<Vec3, kNumLegs> grf = {Vec3(0, 0, 70), Vec3(0, 0, 70), Vec3(0, 0, 70), Vec3(0, 0, 70)};
  for (int k = 0; k < 6; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    c.consume(still_truth(s.utime, k, front - 0.10));  // true margin 0.10
    if (k % 2 == 1) c.consume(test::plan_at(s.utime, k / 2, grf, 0.20, s.utime));
  }
  const Verdict v = c.finish();
  ASSERT_TRUE(v.metrics.controller_margin_disagreement_m);
  EXPECT_NEAR(*v.metrics.controller_margin_disagreement_m, 0.10, 1e-9);
  const Invariant& d = invariant(v, "controller_margin_disagreement_m");
  EXPECT_FALSE(d.pass);
  EXPECT_DOUBLE_EQ(d.threshold, 0.05);
  EXPECT_FALSE(v.pass);
  const std::string text = to_text(v);
  const std::size_t line = text.find("controller_margin_disagreement_m");
  ASSERT_NE(line, std::string::npos) << text;
  EXPECT_NE(text.substr(line, text.find('\n', line) - line).find("FAIL"), std::string::npos) << text;
}

TEST(SessionChecker, TwoFootSupportIsReportedAndViolates) {
  // FR and RL swing on ticks 0-9 of 20: the polygon is the FL-RR diagonal, margin <= 0.
  CheckParams p = params();
  SessionChecker c(p);
  for (int k = 0; k < 20; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k < 10) s.foot_contact[0] = s.foot_contact[3] = false;
    c.consume(s);
    c.consume(still_truth(s.utime, k, 0.0));
  }
  const Verdict v = c.finish();
  EXPECT_DOUBLE_EQ(v.metrics.two_foot_support_percent, 50.0);
  EXPECT_NEAR(v.metrics.two_foot_support_s, 0.5 * 19 * 0.002, 1e-12);
  EXPECT_GE(v.metrics.violation_ticks, 10);
}

TEST(SessionChecker, AnEmptyWindowHasNoStabilityFigures) {
  CheckParams p = params();
  p.thresholds.window_start_s = 1.0;  // after the end of a 0.2 s session
  SessionChecker c(p);
  for (int k = 0; k < 100; ++k) c.consume(standing_state(p.robot, k));
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.state_ticks, 0);
  EXPECT_TRUE(std::isnan(v.metrics.violation_percent));
  EXPECT_TRUE(std::isnan(v.metrics.rms_pitch_deg));
  EXPECT_FALSE(v.pass);  // min_margin_m has nothing to show
  ASSERT_FALSE(v.warnings.empty());
}

TEST(SessionChecker, WindowSkipsTheStart) {
  CheckParams p = params();
  p.thresholds.window_start_s = 0.1;  // 50 ticks
  SessionChecker c(p);
  for (int k = 0; k < 100; ++k) {
    const aliengo_state_t s = standing_state(p.robot, k);
    c.consume(s);
    c.consume(still_truth(s.utime, k, k < 50 ? 10.0 : 0.0));  // outside the polygon before the window
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.state_ticks, 50);
  EXPECT_EQ(v.metrics.violation_ticks, 0);
}

TEST(SessionChecker, JointLimitsAndStaleness) {
  CheckParams p = params();
  SessionChecker c(p);
  for (int k = 0; k < 10; ++k) {
    aliengo_state_t s = standing_state(p.robot, k);
    if (k == 3) s.tau_est[2] = 50.0;  // calf limit 44.4
    if (k == 4 || k == 5) s.q[0] = 1.5;  // hip limit 1.22
    c.consume(s);
    aliengo_command_t cmd{};
    cmd.utime = s.utime;
    cmd.inputs = {input_ref_t{channel::kAliengoState, k, s.utime - (k == 7 ? 15000 : 0)}};
    cmd.n_inputs = 1;
    c.consume(cmd);
  }
  const Verdict v = c.finish();
  EXPECT_EQ(v.metrics.torque_limit_violations, 1);
  EXPECT_EQ(v.metrics.position_limit_violations, 2);
  EXPECT_NEAR(*v.metrics.max_state_staleness_s, 0.015, 1e-12);
  EXPECT_FALSE(invariant(v, "max_state_staleness_s").pass);
}

TEST(Thresholds, ScenarioSectionOverridesDefaultsAndNamesBadFields) {
  const Thresholds t = parse_thresholds("name: x\nchecks:\n  max_violation_percent: 7.5\n  max_state_gaps: 2\n", "s.yaml");
  EXPECT_DOUBLE_EQ(t.max_violation_percent, 7.5);
  EXPECT_EQ(t.max_state_gaps, 2);
  EXPECT_DOUBLE_EQ(t.violation_margin_m, 0.04);
  EXPECT_DOUBLE_EQ(t.window_start_s, 1.0);
  EXPECT_DOUBLE_EQ(parse_thresholds("name: x\n", "s.yaml").max_violation_percent, Thresholds{}.max_violation_percent);
  try {
    parse_thresholds("checks:\n  max_violaton_percent: 3\n", "s.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: checks.max_violaton_percent"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_thresholds("checks:\n  max_state_gaps: 1.5\n", "s.yaml"), ConfigError);
  // Inside sim/'s `scenario:` mapping too.
  EXPECT_DOUBLE_EQ(parse_thresholds("scenario:\n  name: x\n  checks: {min_margin_m: 0.01}\n", "s.yaml").min_margin_m, 0.01);
  EXPECT_THROW(parse_thresholds("checks:\n  max_tilt_deg: -1\n", "s.yaml"), ConfigError);
}

}  // namespace
}  // namespace zimp::checks

namespace zimp::checks {
namespace {
TEST(ScenarioParams, PayloadFromSimSchemaOrFlatKeys) {
  EXPECT_DOUBLE_EQ(scenario_payload_kg("scenario:\n  name: a\n  payload: 2.5\n", "a.yaml"), 2.5);
  EXPECT_DOUBLE_EQ(scenario_payload_kg("payload_kg: 5\n", "b.yaml"), 5.0);
  EXPECT_DOUBLE_EQ(scenario_payload_kg("payload: {mass_kg: 8}\n", "c.yaml"), 8.0);
  EXPECT_DOUBLE_EQ(scenario_payload_kg("name: none\n", "d.yaml"), 0.0);
  EXPECT_THROW(scenario_payload_kg("scenario:\n  payload: -1\n", "e.yaml"), ConfigError);
}
}  // namespace
}  // namespace zimp::checks
