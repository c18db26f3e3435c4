// The structured solver finds Ipopt's optimum on every MPC problem of a short walking session
// (issue 10's tolerances: cost 1e-5 relative, every force 1e-3 N, violation 1e-6; the 60 s
// sessions go through `zimp analyze solvers`).
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"
#include "mpc_capture.hpp"
#include "mpc_fixtures.hpp"
#include "zimp/controller/structured_solver.hpp"

namespace zimp::test {
namespace {

TEST(SolverAgreement, StructuredMatchesIpoptOnEveryProblemOfAWalkUnderImpulses) {
  // Back-diagonal crawl at duty 0.8 with 2 kg under the Table I impulse train: stand, start,
  // walk and a pulse (at 2 s of the walk), so every contact set and an active slack appear.
  WalkRun run = benchmark_walks(3.0).front();
  run.stand_s = 0.5;
  const controller::ControllerParams params = stock_controller(run.gait_file);
  const std::vector<CapturedProblem> problems = capture_walk(params, run);
  ASSERT_GT(problems.size(), 100u);
  const controller::StructuredMpcSolver structured;
  const controller::IpoptMpcSolver reference = controller::mpc_fixtures::tight_ipopt();
  int compared = 0;
  for (std::size_t n = 0; n < problems.size(); ++n) {
    const CapturedProblem& c = problems[n];
    const controller::SolveResult s = structured.solve(c.problem, c.warm);
    const controller::SolveResult i = reference.solve(c.problem, c.warm);
    ASSERT_EQ(s.status, controller::SolveStatus::Ok) << "problem " << n << ": " << s.message;
    ASSERT_EQ(i.status, controller::SolveStatus::Ok) << "problem " << n << ": " << i.message;
    EXPECT_TRUE(controller::mpc_fixtures::agree(c.problem, s, i)) << "problem " << n;
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(problems.size()));
}

}  // namespace
}  // namespace zimp::test
