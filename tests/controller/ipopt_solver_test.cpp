// The Ipopt MPC solver on problems with known answers.
#include <gtest/gtest.h>

#include "mpc_fixtures.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/srbd_mpc.hpp"

namespace zimp::controller {
namespace {

using mpc_fixtures::scalar;

TEST(IpoptSolver, UnconstrainedScalarMatchesTheClosedForm) {
  const SolveResult r = IpoptMpcSolver().solve(scalar(0, 1, 3, 1, 10, -10), {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  EXPECT_NEAR(r.solution.u[0][0], 0.75, 1e-6);  // q r / (q + w)
  EXPECT_NEAR(r.solution.x[0][0], 0.75, 1e-6);
  EXPECT_NEAR(r.solution.slack[0], 0.0, 1e-6);
  EXPECT_GT(r.iterations, 0);
}

TEST(IpoptSolver, ActiveBoundAndSoftRowUseTheSlack) {
  // u <= 0.5 binds; the soft row u + s >= 2 needs s = 1.5 (any less costs more in the row).
  const SolveResult r = IpoptMpcSolver().solve(scalar(0, 1, 3, 1, 0.5, 2.0), {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  EXPECT_NEAR(r.solution.u[0][0], 0.5, 1e-6);
  EXPECT_NEAR(r.solution.slack[0], 1.5, 1e-6);
}

TEST(IpoptSolver, InvalidProblemIsAFailureNotACrash) {
  MpcProblem p = scalar(0, 1, 3, 1, 1, 0);
  p.stages[0].b = Eigen::MatrixXd::Zero(2, 1);
  const SolveResult r = IpoptMpcSolver().solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("invalid problem"), std::string::npos);
}

TEST(IpoptSolver, StandingSrbdCarriesTheWeightEvenlyWithoutSlack) {
  MpcParams m = test::reference_mpc_params();
  m.com_offset = Vec3::Zero();
  const Feet feet{Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)};
  SrbdStage st;
  st.feet = feet;
  st.reference.position = Vec3(0, 0, 0.35);
  st.com_linearisation = st.reference.position;
  const SrbdState x0{Vec3(0, 0, 0.35), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const MpcProblem p = build_srbd_problem(m, x0, std::vector<SrbdStage>(static_cast<std::size_t>(m.horizon), st), {});
  const SolveResult r = IpoptMpcSolver().solve(p, {});
  ASSERT_EQ(r.status, SolveStatus::Ok) << r.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.solution.u[0][3 * i + 2], m.mass * kGravity / 4, 0.5);
  EXPECT_NEAR(r.solution.slack[0], 0.0, 1e-6);
  EXPECT_NEAR(r.solution.x.back()[2], 0.35, 1e-3);
  // The warm-started re-solve lands on the same answer.
  const SolveResult again = IpoptMpcSolver().solve(p, shift_solution(r.solution, m.dt, m.dt));
  ASSERT_EQ(again.status, SolveStatus::Ok);
  EXPECT_NEAR(again.solution.u[0][2], r.solution.u[0][2], 1e-3);
}

}  // namespace
}  // namespace zimp::controller
