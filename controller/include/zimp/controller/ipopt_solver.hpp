#pragma once
// The reference MpcSolver: Ipopt 3.11 (interior point, MUMPS), exact sparse derivatives and the
// options that suit a convex QP (constant Hessian and Jacobians, Mehrotra predictor-corrector).
// Single-threaded; a fresh IpoptApplication per solve keeps solve() free of hidden state, and
// there is no clock inside a solve (no max_cpu_time: a deadline would make its answer depend on
// the machine's load). Constructing one makes the process's BLAS single-threaded.

#include "zimp/controller/mpc_problem.hpp"

namespace zimp::controller {

struct IpoptOptions {
  int max_iterations = 100;
  double tolerance = 1e-6;
  int print_level = 0;  // Ipopt's own log on stdout (5 to debug a problem)
};

class IpoptMpcSolver final : public MpcSolver {
 public:
  explicit IpoptMpcSolver(IpoptOptions options = {});
  SolveResult solve(const MpcProblem& problem, const WarmStart& warm) const override;
  std::string name() const override { return "ipopt"; }

 private:
  IpoptOptions options_;
};

// Sets the BLAS found in the process (OpenBLAS, BLIS or MKL, whichever is loaded; the reference
// BLAS is single-threaded already) to one thread: a threaded BLAS under MUMPS sums in an order
// that depends on thread timing, and DESIGN.md's determinism rules want solvers single-threaded
// in every binary, not only where a script exported OPENBLAS_NUM_THREADS=1.
void force_single_threaded_blas();

}  // namespace zimp::controller
