#pragma once
// MPC problems captured from closed-loop walks on the MuJoCo plant (closed_loop.hpp): what the
// solver benchmark and the solver agreement tests run on, instead of one frozen standing state.

#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "zimp/controller/mpc_problem.hpp"

namespace zimp::test {

struct CapturedProblem {
  controller::MpcProblem problem;
  controller::WarmStart warm;  // as the controller gave it
};

// Passes every solve to `inner` and keeps a copy of what it was asked.
class RecordingSolver final : public controller::MpcSolver {
 public:
  explicit RecordingSolver(const controller::MpcSolver& inner) : inner_(inner) {}
  controller::SolveResult solve(const controller::MpcProblem& p, const controller::WarmStart& w) const override {
    seen.push_back({p, w});
    return inner_.solve(p, w);
  }
  std::string name() const override { return inner_.name(); }
  mutable std::vector<CapturedProblem> seen;

 private:
  const controller::MpcSolver& inner_;
};

// One walk of `run` with the config's solver, every MPC problem it built.
std::vector<CapturedProblem> capture_walk(const controller::ControllerParams& params, WalkRun run);

// The walks the benchmark takes its problems from: back-diagonal and circular crawl (duty 0.8),
// 2 kg under the Table I impulse train and 5 kg under the 20 N sinusoid, `walk_s` each.
std::vector<WalkRun> benchmark_walks(double walk_s);

// A problem of the ARMPC's shape from an SRBD one: the state grows by the arm's three joint
// angles and rates (18), linearised about the loaded arm's equilibrium with the core arm model
// (mass matrix, springs, dampers, gravity stiffness), coupled both ways with the base through
// the payload (the base's acceleration drives the arm; the arm's reaction moves the base),
// discretised exactly (matrix exponential); arm costs (5 on angles, 10 on rates) and an arm
// term in every soft row (the load's shift of the ZMP).
controller::MpcProblem armpc_shaped(const controller::MpcProblem& srbd, double payload_kg, double dt);

}  // namespace zimp::test
