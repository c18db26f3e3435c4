#pragma once
// The reference MpcSolver: Ipopt 3.11 (interior point, MUMPS), exact sparse derivatives and the
// options that suit a convex QP (constant Hessian and Jacobians, Mehrotra predictor-corrector).
// Single-threaded; a fresh IpoptApplication per solve keeps solve() free of hidden state.

#include "zimp/controller/mpc_problem.hpp"

namespace zimp::controller {

struct IpoptOptions {
  int max_iterations = 100;
  double tolerance = 1e-6;
  double max_cpu_time_s = 1.0;
  int print_level = 0;  // Ipopt's own log on stdout (5 to debug a problem)
};

class IpoptMpcSolver final : public MpcSolver {
 public:
  explicit IpoptMpcSolver(IpoptOptions options = {}) : options_(options) {}
  SolveResult solve(const MpcProblem& problem, const WarmStart& warm) const override;
  std::string name() const override { return "ipopt"; }

 private:
  IpoptOptions options_;
};

}  // namespace zimp::controller
