// The structured MPC solver: closed-form answers, active bounds and rows, slack, infeasibility,
// bad scaling, determinism, and agreement with Ipopt on SRBD problems.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mpc_fixtures.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/structured_solver.hpp"

namespace zimp::controller {
namespace {

using mpc_fixtures::agree;
using mpc_fixtures::double_integrator;
using mpc_fixtures::standing_srbd;
using mpc_fixtures::tight_ipopt;

// Finite-horizon LQR by its own backward recursion (cost on x_{k+1} for stage k, as MpcProblem).
std::vector<Eigen::VectorXd> lqr_inputs(const MpcProblem& p) {
  const int n = p.horizon();
  const MpcStage& s = p.stages.front();
  const Eigen::MatrixXd q = 2 * s.q_diag.asDiagonal().toDenseMatrix(), r = 2 * s.r_diag.asDiagonal().toDenseMatrix();
  std::vector<Eigen::MatrixXd> gains(static_cast<std::size_t>(n));
  Eigen::MatrixXd pk = q;  // Hessian of the cost to go of x_N
  for (int k = n - 1; k >= 0; --k) {
    const Eigen::MatrixXd g = r + s.b.transpose() * pk * s.b;
    gains[static_cast<std::size_t>(k)] = g.ldlt().solve(s.b.transpose() * pk * s.a);
    pk = q + s.a.transpose() * pk * (s.a - s.b * gains[static_cast<std::size_t>(k)]);
  }
  std::vector<Eigen::VectorXd> u;
  Eigen::VectorXd x = p.x0;
  for (int k = 0; k < n; ++k) {
    u.push_back(-gains[static_cast<std::size_t>(k)] * x);
    x = s.a * x + s.b * u.back();
  }
  return u;
}

TEST(StructuredSolver, UnconstrainedLqrMatchesTheRiccatiRecursion) {
  const MpcProblem p = double_integrator(30, 1e20, -1e20);
  const SolveResult r = StructuredMpcSolver().solve(p, {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  const std::vector<Eigen::VectorXd> u = lqr_inputs(p);
  for (int k = 0; k < p.horizon(); ++k) {
    EXPECT_NEAR(r.solution.u[static_cast<std::size_t>(k)][0], u[static_cast<std::size_t>(k)][0], 1e-6) << "stage " << k;
    EXPECT_NEAR(r.solution.slack[static_cast<std::size_t>(k)], 0.0, 1e-6);
  }
  EXPECT_LT(r.iterations, 30);
}

TEST(StructuredSolver, ScalarClosedFormsWithABoundAndASoftRow) {
  // x1 = x0 + u; cost 3 (x1 - 1)^2 + u^2: u = 0.75 free; with u <= 0.5 the bound holds it, and
  // the soft row u + s >= 2 is met by its slack, s = 1.5.
  MpcProblem p = mpc_fixtures::scalar(0, 1, 3, 1, 10, -10);
  SolveResult r = StructuredMpcSolver().solve(p, {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  EXPECT_NEAR(r.solution.u[0][0], 0.75, 1e-7);
  EXPECT_NEAR(r.solution.x[0][0], 0.75, 1e-7);
  p = mpc_fixtures::scalar(0, 1, 3, 1, 0.5, 2.0);
  r = StructuredMpcSolver().solve(p, {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  EXPECT_NEAR(r.solution.u[0][0], 0.5, 1e-7);
  EXPECT_NEAR(r.solution.slack[0], 1.5, 1e-7);
}

TEST(StructuredSolver, StandingSrbdMatchesIpopt) {
  const MpcProblem p = standing_srbd({true, true, true, true}, Vec3::Zero());
  const SolveResult s = StructuredMpcSolver().solve(p, {});
  const SolveResult i = tight_ipopt().solve(p, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  EXPECT_TRUE(agree(p, s, i));
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(s.solution.u[0][3 * f + 2], test::reference_mpc_params().mass * kGravity / 4, 0.5);
}

TEST(StructuredSolver, SwingFootStaysAtZeroAndFrictionRowsHold) {
  // FR in the air (equal bounds 0) and a reference that asks for a sideways push beyond the
  // friction pyramid on the others: the swing foot's force is exactly zero and the pyramid's
  // rows are active, as in Ipopt's answer.
  MpcProblem p = standing_srbd({false, true, true, true}, Vec3(0, 3.0, 0));
  const SolveResult s = StructuredMpcSolver().solve(p, {});
  const SolveResult i = tight_ipopt().solve(p, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  EXPECT_TRUE(agree(p, s, i));
  for (const auto& u : s.solution.u) EXPECT_EQ(u.head<3>(), Eigen::Vector3d::Zero().eval());
  const double mu = friction_pyramid_coefficient(test::reference_mpc_params());
  double tightest = 1e9;
  for (const auto& u : s.solution.u) {
    for (int f = 1; f < 4; ++f) {
      tightest = std::min({tightest, mu * u[3 * f + 2] - std::abs(u[3 * f]), mu * u[3 * f + 2] - std::abs(u[3 * f + 1])});
    }
  }
  EXPECT_NEAR(tightest, 0.0, 1e-5);  // some foot pushes sideways at its friction limit
}

TEST(StructuredSolver, SoftZmpRowThatCannotHoldIsAbsorbedBySlack) {
  // Two feet down on one side: the ZMP rows with a 0.3 m margin cannot hold, the slack carries
  // the difference, and the answer is Ipopt's.
  MpcParams m = test::reference_mpc_params();
  m.zmp_margin = 0.3;
  const MpcProblem p = standing_srbd({true, false, false, true}, Vec3::Zero(), m);
  const SolveResult s = StructuredMpcSolver().solve(p, {});
  const SolveResult i = tight_ipopt().solve(p, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  // The two feet (FR, RL) are 0.55 m apart: a 0.3 m margin from both ends needs 0.025 m of slack.
  const double half_length = 0.5 * std::hypot(0.48, 0.268);
  EXPECT_GT(s.solution.slack[0], 0.3 - half_length - 1e-6);
  EXPECT_TRUE(agree(p, s, i));
  EXPECT_LT(mpc_violation(p, s.solution).max(), 1e-6);
}

TEST(StructuredSolver, HardRowThatCannotHoldIsInfeasible) {
  // |u| <= 1 while a hard row of stage 1 asks x_1 >= 5 from x_0 = (1, 0): out of reach.
  MpcProblem p = double_integrator(3, 1.0, -1.0);
  p.stages[1].hard.cx = Eigen::MatrixXd::Zero(1, 2);
  p.stages[1].hard.cx(0, 0) = 1.0;
  p.stages[1].hard.cu = Eigen::MatrixXd::Zero(1, 1);
  p.stages[1].hard.lower = Eigen::VectorXd::Constant(1, 5.0);
  p.stages[1].hard.upper = Eigen::VectorXd::Constant(1, 1e20);
  const SolveResult r = StructuredMpcSolver().solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message << " after " << r.iterations;
  for (const auto& u : r.solution.u) EXPECT_TRUE(u.allFinite());
  // A row with nothing free in it that cannot hold, and crossed bounds: found before iterating.
  MpcProblem q = double_integrator(3, 1.0, -1.0);
  q.stages[0].hard.cx = Eigen::MatrixXd::Zero(1, 2);
  q.stages[0].hard.cu = Eigen::MatrixXd::Zero(1, 1);
  q.stages[0].hard.lower = Eigen::VectorXd::Constant(1, 1.0);
  q.stages[0].hard.upper = Eigen::VectorXd::Constant(1, 2.0);
  EXPECT_EQ(StructuredMpcSolver().solve(q, {}).status, SolveStatus::Infeasible);
  q = double_integrator(3, 1.0, -1.0);
  q.stages[2].u_lower[0] = 2.0;
  EXPECT_EQ(StructuredMpcSolver().solve(q, {}).status, SolveStatus::Infeasible);
}

TEST(StructuredSolver, BadlyScaledProblemConverges) {
  // Weights from 1e-5 to 1e5, as the stock config has (forces 1e-5, slack 1e5, height 1e3).
  MpcParams m = test::reference_mpc_params();
  m.w_force = 1e-5;
  m.slack_quadratic = 1e5;
  m.w_pos = Vec3(1e-5, 1e5, 1e3);
  m.w_rpy = Vec3(1e5, 1e-5, 50);
  const MpcProblem p = standing_srbd({true, true, false, true}, Vec3(0.02, -0.01, 0), m);
  const SolveResult s = StructuredMpcSolver().solve(p, {});
  const SolveResult i = tight_ipopt().solve(p, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  EXPECT_TRUE(agree(p, s, i));
}

bool same_bits(const MpcTrajectory& a, const MpcTrajectory& b) {
  if (a.u.size() != b.u.size() || a.x.size() != b.x.size()) return false;
  for (std::size_t k = 0; k < a.u.size(); ++k) {
    if (a.u[k].size() != b.u[k].size() || std::memcmp(a.u[k].data(), b.u[k].data(), sizeof(double) * a.u[k].size()) != 0 ||
        std::memcmp(a.x[k].data(), b.x[k].data(), sizeof(double) * a.x[k].size()) != 0 ||
        std::memcmp(&a.slack[k], &b.slack[k], sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

TEST(StructuredSolver, SameProblemAndWarmStartGiveTheSameBits) {
  const MpcProblem p = standing_srbd({true, true, false, true}, Vec3(0.03, 0, 0));
  const StructuredMpcSolver fresh;
  const SolveResult first = fresh.solve(p, {});
  const WarmStart warm = shift_solution(first.solution, 0.02, test::reference_mpc_params().dt);
  const SolveResult a = fresh.solve(p, warm);
  // A solver that has solved other problems (more rows, other contacts) before: same bits.
  const StructuredMpcSolver used;
  used.solve(standing_srbd({true, true, true, true}, Vec3(0, 0.5, 0)), {});
  used.solve(double_integrator(40, 1.0, -1.0), {});
  const SolveResult b = used.solve(p, warm);
  ASSERT_EQ(a.status, SolveStatus::Ok);
  EXPECT_TRUE(same_bits(a.solution, b.solution));
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(StructuredSolver, InvalidOrNonFiniteProblemIsAFailureNotACrash) {
  MpcProblem p = double_integrator(3, 1.0, -1.0);
  p.stages[1].b = Eigen::MatrixXd::Zero(3, 1);
  SolveResult r = StructuredMpcSolver().solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("invalid problem"), std::string::npos);
  p = double_integrator(3, 1.0, -1.0);
  p.stages[1].x_ref[0] = std::nan("");
  r = StructuredMpcSolver().solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::Failed);
  // A warm start full of NaN is ignored, not propagated.
  p = double_integrator(3, 1.0, -1.0);
  WarmStart nan_guess = shift_solution(StructuredMpcSolver().solve(p, {}).solution, 0.0, 1.0);
  for (auto& u : nan_guess.guess.u) u.setConstant(std::nan(""));
  r = StructuredMpcSolver().solve(p, nan_guess);
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  for (const auto& u : r.solution.u) EXPECT_TRUE(u.allFinite());
}

TEST(ShiftSolution, MovesByTheElapsedTime) {
  MpcTrajectory t;
  for (int k = 0; k < 5; ++k) {
    t.u.push_back(Eigen::VectorXd::Constant(1, k));
    t.x.push_back(Eigen::VectorXd::Constant(1, 10.0 * (k + 1)));  // x at (k + 1) dt
    t.slack.push_back(0.1 * k);
  }
  const WarmStart one = shift_solution(t, 0.05, 0.05);  // exactly one node: drop the first
  EXPECT_DOUBLE_EQ(one.guess.u[0][0], 1.0);
  EXPECT_DOUBLE_EQ(one.guess.x[0][0], 20.0);
  EXPECT_DOUBLE_EQ(one.guess.u[4][0], 4.0);  // the last node held
  EXPECT_DOUBLE_EQ(one.guess.x[4][0], 50.0);
  const WarmStart part = shift_solution(t, 0.02, 0.05);  // 0.4 of a node
  EXPECT_DOUBLE_EQ(part.guess.u[0][0], 0.0);  // the new node's middle (0.045 s) is in old node 0
  EXPECT_DOUBLE_EQ(part.guess.u[1][0], 1.0);  // 0.095 s: old node 1
  EXPECT_DOUBLE_EQ(part.guess.u[2][0], 2.0);  // 0.145 s
  EXPECT_NEAR(part.guess.x[0][0], 14.0, 1e-12);  // state at 0.07 s: between 10 (0.05 s) and 20
  const WarmStart late = shift_solution(t, 0.03, 0.05);  // 0.6 of a node
  EXPECT_DOUBLE_EQ(late.guess.u[0][0], 1.0);  // 0.055 s: old node 1
}

}  // namespace
}  // namespace zimp::controller
