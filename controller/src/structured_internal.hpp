#pragma once
// The structured solver's parts, each a plain function over the workspace
// (structured_workspace.hpp): loading the problem, the starting point, residuals, the Riccati
// factorisation and solve of the Newton system, and the infeasibility certificates.

#include "structured_workspace.hpp"

namespace zimp::controller::structured {

struct LoadResult {
  SolveStatus status = SolveStatus::Ok;
  const char* message = nullptr;  // why, when not Ok (a literal: loading never allocates)
};

// Fills the stage data of `w` from the problem (structured_problem.cpp).
LoadResult load_problem(const MpcProblem& problem, Workspace& w);

// Inputs from the warm start when one is given (else the optimum without the inequalities)
// inside their bounds, states rolled out through the dynamics, inequality slacks and multipliers
// strictly positive, every complementarity product the same.
void initial_point(const MpcProblem& problem, const WarmStart* warm, Workspace& w);

// The inputs alone: the warm start's or the references, inside their bounds, states rolled out.
// Finite whatever happened before (the failure fallback).
void reference_point(const MpcProblem& problem, const WarmStart* warm, Workspace& w);

// Infinity norms of the residual blocks and the mean complementarity product.
struct Residuals {
  double stationarity = 0, dynamics = 0, inequality = 0, gap = 0;
  double largest_product = 0;  // the largest t_i lam_i: how far the least converged inequality is
};
Residuals compute_residuals(Workspace& w);

// The Riccati factorisation of the Newton system at the current iterate (structured_riccati.cpp).
// False when a stage's G is not positive definite even after the pivot floor: a failed solve.
bool factor_newton(Workspace& w);

// One Newton direction for the complementarity right-hand sides in each block's `rc`, into the
// stages' *_dir members and each block's dt, dlam; the dynamics' multipliers' (dpi_dir) only
// `with_multipliers` (the predictor needs the step to the boundary alone).
void solve_newton(Workspace& w, bool with_multipliers);

// Certificates (structured_certificates.cpp), tested on the current iterate: multipliers that
// prove no input sequence satisfies the constraints, or a direction along which the cost falls
// without bound. Each returns a description when it holds, else nullptr.
const char* primal_infeasibility(const Workspace& w);
const char* dual_infeasibility(const Workspace& w);

}  // namespace zimp::controller::structured
