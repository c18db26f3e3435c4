// The MPC's output cost (Y x - yr)' diag(w) (Y x - yr) on x_{k+1} (mpc_problem.hpp), which the
// end-effector tracking term is built on: it is the diagonal cost when Y = I, both solvers find
// the same optimum with a coupled output, and a malformed one is refused.
#include <gtest/gtest.h>

#include "mpc_fixtures.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/structured_solver.hpp"

namespace zimp::controller {
namespace {

// The same weights once as the diagonal state cost and once as an output cost through Y = I.
TEST(OutputCost, AnIdentityOutputIsTheDiagonalCost) {
  const MpcProblem diagonal = mpc_fixtures::double_integrator(15, 2.0, -2.0);
  MpcProblem output = diagonal;
  for (MpcStage& s : output.stages) {
    s.y_map = Eigen::MatrixXd::Identity(2, 2);
    s.y_ref = s.x_ref;
    s.y_weight = s.q_diag;
    s.q_diag.setZero();
  }
  ASSERT_EQ(validate_problem(output), "");
  const StructuredMpcSolver structured;
  const IpoptMpcSolver ipopt = mpc_fixtures::tight_ipopt();
  for (const MpcSolver* solver : std::initializer_list<const MpcSolver*>{&structured, &ipopt}) {
    const SolveResult a = solver->solve(diagonal, {});
    const SolveResult b = solver->solve(output, {});
    ASSERT_EQ(a.status, SolveStatus::Ok) << a.message;
    ASSERT_EQ(b.status, SolveStatus::Ok) << b.message;
    EXPECT_NEAR(mpc_objective(output, b.solution), mpc_objective(diagonal, a.solution), 1e-9);
    for (std::size_t k = 0; k < a.solution.u.size(); ++k) EXPECT_NEAR((a.solution.u[k] - b.solution.u[k]).norm(), 0.0, 1e-6);
  }
}

// A standing robot asked to carry a point 0.55 m ahead of its CoM (an end-effector) 5 cm lower:
// the output couples height and pitch, which the diagonal cost never does. The structured
// solver finds Ipopt's optimum, and the point moves toward its reference.
TEST(OutputCost, ACoupledOutputMatchesIpoptAndMovesThePoint) {
  const MpcProblem plain = mpc_fixtures::standing_srbd({true, true, true, true}, Vec3::Zero());
  MpcProblem tracked = plain;
  // Point height z + 0.55 * (-pitch) for small angles (x forward, pitch about y nose-down
  // positive: the point ahead goes down), as one row over the SRBD state (position, rpy, ...).
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(1, plain.nx());
  y(0, 2) = 1.0;
  y(0, 4) = -0.55;
  const double start = (y * plain.x0)[0];
  for (MpcStage& s : tracked.stages) {
    s.y_map = y;
    s.y_ref = Eigen::VectorXd::Constant(1, start - 0.05);
    s.y_weight = Eigen::VectorXd::Constant(1, 2000.0);
  }
  const StructuredMpcSolver structured;
  const SolveResult s = structured.solve(tracked, {});
  const SolveResult i = mpc_fixtures::tight_ipopt().solve(tracked, {});
  ASSERT_EQ(s.status, SolveStatus::Ok) << s.message;
  ASSERT_EQ(i.status, SolveStatus::Ok) << i.message;
  EXPECT_TRUE(mpc_fixtures::agree(tracked, s, i));
  const SolveResult untracked = structured.solve(plain, {});
  ASSERT_EQ(untracked.status, SolveStatus::Ok);
  const double moved = (y * s.solution.x.back())[0] - start;
  EXPECT_LT(moved, -0.02) << "the point should go most of the 5 cm down";
  EXPECT_NEAR((y * untracked.solution.x.back())[0] - start, 0.0, 0.005);
}

TEST(OutputCost, MalformedOutputsAreRefused) {
  MpcProblem p = mpc_fixtures::double_integrator(3, 1.0, -1.0);
  MpcStage& s = p.stages[1];
  s.y_map = Eigen::MatrixXd::Identity(1, 2);
  s.y_ref = Eigen::VectorXd::Zero(1);
  s.y_weight = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(validate_problem(p), "stage 1: output cost size");
  s.y_weight = Eigen::VectorXd::Constant(1, -1.0);
  EXPECT_EQ(validate_problem(p), "stage 1: negative output weight (the problem must be convex)");
  s.y_weight[0] = 1.0;
  s.y_ref[0] = std::nan("");
  EXPECT_EQ(validate_problem(p), "stage 1: output cost not finite");
  s.y_ref[0] = 0.0;
  EXPECT_EQ(validate_problem(p), "");
  EXPECT_EQ(StructuredMpcSolver().solve(p, {}).status, SolveStatus::Ok);
}

}  // namespace
}  // namespace zimp::controller
