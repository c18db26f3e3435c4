#pragma once
// The structured MpcSolver: a primal-dual interior-point method (Mehrotra predictor-corrector)
// for MpcProblem exactly as it stands, whose Newton step is a Riccati recursion over the stages
// (cost O(N (nx + nu)^3) an iteration), never a factorisation of the whole KKT system. HPIPM,
// the solver inside acados, is built the same way; Ipopt stays the reference that checks it
// (`zimp analyze solvers`, controller/README.md "The structured solver").
//
// What it solves is what IpoptMpcSolver solves, variable for variable: inputs with equal bounds
// are fixed (eliminated from the stage), each stage's slack is one more input with s >= 0 that
// every soft row of the stage shares, hard rows are two-sided, x_0 is given.
//
// Memory: every stage's matrices have compile-time maximum sizes (below), so once the workspace
// holds as many stages as the horizon, a solve allocates nothing (solve_into). Determinism: no
// threads, no clocks, and a buffer's layout depends only on the problem being solved, never on
// the problems solved before it: the same problem and warm start give the same bits.

#include <memory>
#include <string>

#include "zimp/controller/mpc_problem.hpp"

namespace zimp::controller {

// The largest problem the workspace takes (per stage). The ARMPC's 18 states fit.
inline constexpr int kStructuredMaxStates = 24;
inline constexpr int kStructuredMaxInputs = 24;  // the problem's inputs; the slack comes on top
inline constexpr int kStructuredMaxRows = 48;    // one-sided rows: a two-sided hard row counts twice

struct StructuredOptions {
  int max_iterations = 50;
  // Converged when every residual and every complementarity product is below this times
  // (1 + the data's scale: its largest gradient, bound or right-hand side). 1e-13: the forces
  // of the walking sessions' problems then agree with Ipopt's to 1e-3 N (their distribution
  // over the feet has a curvature of 2e-5 only, the force weight); at 1e-11, to 1e-2 N.
  double tolerance = 1e-13;
  // An iteration stopped by the limit or by rounding returns its last iterate that met this.
  double acceptable_tolerance = 1e-9;
  // Start from the warm start's inputs instead of the optimum without the inequalities. Off, as
  // in HPIPM: an interior point gains little from a primal guess that sits on the bounds the last
  // solution had active. Measured on the 800 problems of four walking sessions (horizon 20):
  // 8.3 iterations on average from the unconstrained optimum, 9.4 from the shifted last solution.
  bool use_warm_start = false;
  int print_level = 0;  // 1: one line an iteration on stderr (residuals, gap, step), to debug a problem
};

struct StructuredWorkspace;  // solver scratch, internal

class StructuredMpcSolver final : public MpcSolver {
 public:
  explicit StructuredMpcSolver(StructuredOptions options = {});
  ~StructuredMpcSolver() override;
  StructuredMpcSolver(const StructuredMpcSolver&) = delete;
  StructuredMpcSolver& operator=(const StructuredMpcSolver&) = delete;

  SolveResult solve(const MpcProblem& problem, const WarmStart& warm) const override;
  std::string name() const override { return "structured"; }

  // The same solve into `out`, reusing its vectors: no heap allocation once the workspace holds
  // problem.horizon() stages (reserve, or any earlier solve that long) and `out` came from an
  // earlier solve of the same dimensions.
  void solve_into(const MpcProblem& problem, const WarmStart& warm, SolveResult& out) const;
  void reserve(int horizon) const;

 private:
  StructuredOptions options_;
  // Scratch only: every solve writes what it reads, so nothing carries from one solve to the
  // next. Not for two threads at once (neither is Ipopt with MUMPS).
  std::unique_ptr<StructuredWorkspace> work_;
};

}  // namespace zimp::controller
