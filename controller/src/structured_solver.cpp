// The structured solver's interior-point iteration (Mehrotra predictor-corrector) and its
// public face (structured_solver.hpp).

#include "zimp/controller/structured_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "structured_internal.hpp"

namespace zimp::controller {
namespace structured {
namespace {

constexpr double kFractionToBoundary = 0.995;
constexpr double kNearlyFullAffineStep = 0.99;
constexpr int kStallIterations = 3;  // without a better iterate: stop at the best acceptable one

// The largest step in (0, alpha] that keeps every t and lam of the block positive.
template <typename Ineq>
double max_step(const Ineq& q, int n, const auto& dt, const auto& dlam, double alpha) {
  for (int i = 0; i < n; ++i) {
    if (q.mask[i] == 0.0) continue;
    if (dt[i] < 0) alpha = std::min(alpha, -q.t[i] / dt[i]);
    if (dlam[i] < 0) alpha = std::min(alpha, -q.lam[i] / dlam[i]);
  }
  return alpha;
}

// The largest step in (0, alpha] that keeps every t and lam positive.
double step_to_boundary(const Workspace& w, bool affine, double alpha) {
  for (int k = 0; k < w.horizon; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    for (const auto* q : {&g.box_lo, &g.box_hi}) {
      alpha = max_step(*q, g.m, affine ? q->dt_aff : q->dt, affine ? q->dlam_aff : q->dlam, alpha);
    }
    alpha = max_step(g.rows, g.ng, affine ? g.rows.dt_aff : g.rows.dt, affine ? g.rows.dlam_aff : g.rows.dlam, alpha);
  }
  return alpha;
}

// How close to the boundary a step may go. 0.995 of the way while the iteration is far from the
// solution. Once the affine step is nearly full (the active set is found), 1 - the relative gap,
// Ipopt's tau = max(tau_min, 1 - mu): with a fixed 0.995 the last iterations cut every residual
// by exactly 200x each (the active slacks' boundary sits at a step of 1), now superlinearly.
// Measured on the benchmark's 1,133 H20 problems: 8.7 -> 7.8 mean iterations, the same answers.
// Not from the start: that made 3-5 of each golden walk's 176 plans run to the iteration limit.
double fraction_to_boundary(const Residuals& res, const Workspace& w, double alpha_aff) {
  if (alpha_aff < kNearlyFullAffineStep) return kFractionToBoundary;
  return std::max(kFractionToBoundary, 1.0 - res.gap / (1.0 + w.data_scale));
}

// Mean complementarity product after a step alpha along the affine direction.
double gap_after_affine_step(const Workspace& w, double alpha) {
  double gap = 0.0;
  for (int k = 0; k < w.horizon; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    const auto add = [&](const auto& q, int n) {
      for (int i = 0; i < n; ++i) gap += q.mask[i] * (q.t[i] + alpha * q.dt_aff[i]) * (q.lam[i] + alpha * q.dlam_aff[i]);
    };
    add(g.box_lo, g.m);
    add(g.box_hi, g.m);
    add(g.rows, g.ng);
  }
  return w.inequalities > 0 ? gap / w.inequalities : 0.0;
}

template <typename Ineq>
void set_rc(Ineq& q, int n, double target, double second_order_weight) {
  for (int i = 0; i < n; ++i) {
    q.rc[i] = q.mask[i] * (q.t[i] * q.lam[i] + second_order_weight * q.dt_aff[i] * q.dlam_aff[i] - target);
  }
}

// rc = t lam + weight dt_aff dlam_aff - target in every block (the predictor: weight 0, target 0).
void set_complementarity_rhs(Workspace& w, double target, double second_order_weight) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    set_rc(g.box_lo, g.m, target, second_order_weight);
    set_rc(g.box_hi, g.m, target, second_order_weight);
    set_rc(g.rows, g.ng, target, second_order_weight);
  }
}

template <typename Ineq>
void keep_affine(Ineq& q) {
  q.dt_aff = q.dt;
  q.dlam_aff = q.dlam;
}

void keep_affine_direction(Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    keep_affine(g.box_lo);
    keep_affine(g.box_hi);
    keep_affine(g.rows);
  }
}

void take_step(Workspace& w, double alpha) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    g.u += alpha * g.du_dir;
    g.x += alpha * g.dx_dir;
    g.pi += alpha * g.dpi_dir;
    for (auto* q : {&g.box_lo, &g.box_hi}) {
      q->t += alpha * q->dt;
      q->lam += alpha * q->dlam;
    }
    g.rows.t += alpha * g.rows.dt;
    g.rows.lam += alpha * g.rows.dlam;
  }
}

bool iterate_is_finite(const Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    if (!g.u.allFinite() || !g.x.allFinite() || !g.pi.allFinite() || !g.rows.lam.allFinite() || !g.rows.t.allFinite() ||
        !g.box_lo.lam.allFinite() || !g.box_hi.lam.allFinite()) {
      return false;
    }
  }
  return true;
}

// The largest residual or complementarity product, relative to the data's scale: converged when
// it is below the tolerance.
double scaled_error(const Residuals& r, const Workspace& w) {
  return std::max({r.stationarity, r.dynamics, r.inequality, r.largest_product}) / (1.0 + w.data_scale);
}

// The iterate as the problem's trajectory: fixed inputs at their value, the slack apart.
void write_solution(const MpcProblem& prob, const Workspace& w, MpcTrajectory& out) {
  const int n = w.horizon, nu = w.nu;
  out.x.resize(static_cast<std::size_t>(n));
  out.u.resize(static_cast<std::size_t>(n));
  out.slack.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Stage& g = w.stages[kk];
    const MpcStage& s = prob.stages[kk];
    out.x[kk] = g.x;
    out.u[kk] = s.u_lower;  // the fixed inputs' value; the free ones follow
    out.slack[kk] = 0.0;
    for (int jj = 0; jj < g.m; ++jj) {
      const int j = g.input_of[static_cast<std::size_t>(jj)];
      if (j == nu) {
        out.slack[kk] = std::max(0.0, g.u[jj]);
      } else {
        out.u[kk][j] = std::clamp(g.u[jj], s.u_lower[j], s.u_upper[j]);
      }
    }
  }
}

void fail(SolveResult& out, SolveStatus status, const char* why) {
  out.status = status;
  out.message.assign(why);
}

// Keeps the iterate's primal part: the best one that met the acceptable tolerance.
void keep_acceptable(Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    g.u_acceptable = g.u;
    g.x_acceptable = g.x;
  }
  w.have_acceptable = true;
}

void restore_acceptable(Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    g.u = g.u_acceptable;
    g.x = g.x_acceptable;
  }
}

// One predictor-corrector step from the current iterate (its residuals `res`), or false when
// the Newton system cannot be factored.
bool predictor_corrector_step(Workspace& w, const Residuals& res, int it, const StructuredOptions& options) {
  // The centring target never goes far below the tolerance: a gap that collapses faster than the
  // residuals leaves the Newton systems too ill-conditioned to finish them (measured on the
  // duty-0.7 problems: stationarity rose from 1e-12 to 1e+1 while the gap fell to 1e-33).
  const double target_floor = 0.1 * options.tolerance * (1.0 + w.data_scale);
  if (!factor_newton(w)) return false;
  // Predictor: the affine-scaling direction, and how far it would cut the gap.
  set_complementarity_rhs(w, 0.0, 0.0);
  solve_newton(w, false);
  keep_affine_direction(w);
  const double alpha_aff = step_to_boundary(w, true, 1.0);
  const double gap_aff = gap_after_affine_step(w, alpha_aff);
  const double centering = res.gap > 0 ? std::pow(std::clamp(gap_aff / res.gap, 0.0, 1.0), 3) : 0.0;
  // Corrector: second-order term and the centring target, on the same factorisation.
  // Mehrotra's second-order term only when the affine step got somewhere: after a blocked one
  // (alpha_aff < 0.1) it is a poor model and its correction made the iteration cycle between
  // the friction bounds of a foot whose force is all but free (weight 1e-5).
  set_complementarity_rhs(w, std::max(centering * res.gap, target_floor), alpha_aff < 0.1 ? 0.0 : 1.0);
  solve_newton(w, true);
  const double tau = fraction_to_boundary(res, w, alpha_aff);  // a full step when the boundary is beyond 1 / tau
  const double alpha = std::min(1.0, tau * step_to_boundary(w, false, 1.0 / tau));
  if (options.print_level > 0) {
    std::fprintf(stderr,
                 "structured %2d: stat %9.2e dyn %9.2e ineq %9.2e gap %9.2e max %9.2e | aff %6.4f sigma %8.2e alpha %6.4f\n",
                 it, res.stationarity, res.dynamics, res.inequality, res.gap, res.largest_product, alpha_aff, centering, alpha);
  }
  take_step(w, alpha);
  return true;
}

}  // namespace

void run(const MpcProblem& prob, const WarmStart& warm, const StructuredOptions& options, Workspace& w, SolveResult& out) {
  out.iterations = 0;
  out.objective = 0.0;
  out.message.clear();
  const LoadResult load = load_problem(prob, w);
  if (load.status != SolveStatus::Ok) {
    fail(out, load.status, load.message);
    return;
  }
  initial_point(prob, options.use_warm_start ? &warm : nullptr, w);
  w.have_acceptable = false;
  out.status = SolveStatus::MaxIterations;
  double best_error = std::numeric_limits<double>::infinity();
  int since_best = 0;
  for (int it = 0;; ++it) {
    const Residuals res = compute_residuals(w);
    if (!std::isfinite(res.stationarity + res.dynamics + res.inequality + res.gap)) {
      fail(out, SolveStatus::Failed, "non-finite iterate");
      break;
    }
    const double error = scaled_error(res, w);
    if (error <= options.tolerance) {
      out.status = SolveStatus::Ok;
      break;
    }
    if (error < best_error) {
      best_error = error;
      since_best = 0;
      if (error <= options.acceptable_tolerance) keep_acceptable(w);
    } else if (++since_best >= kStallIterations && w.have_acceptable) {
      break;  // rounding stops the last digits: the best acceptable iterate is the answer
    }
    if (const char* why = primal_infeasibility(w)) {
      fail(out, SolveStatus::Infeasible, why);
      break;
    }
    if (const char* why = dual_infeasibility(w)) {
      fail(out, SolveStatus::Infeasible, why);
      break;
    }
    if (it == options.max_iterations) break;
    if (!predictor_corrector_step(w, res, it, options)) {
      fail(out, SolveStatus::Failed, "Newton system not positive definite");
      break;
    }
    out.iterations = it + 1;
  }
  // Rounding can stop the last digits of a hard problem: the best iterate that met the
  // acceptable tolerance is then the answer (Ipopt's "solved to acceptable level").
  if ((out.status == SolveStatus::MaxIterations || out.status == SolveStatus::Failed) && w.have_acceptable) {
    restore_acceptable(w);
    out.status = SolveStatus::Ok;
    out.message.assign("acceptable");
  }
  if (!iterate_is_finite(w)) {
    // Never hand out a non-finite input: the failure keeps the problem's own references.
    fail(out, SolveStatus::Failed, "non-finite iterate");
    reference_point(prob, nullptr, w);
  }
  write_solution(prob, w, out.solution);
  out.objective = mpc_objective(prob, out.solution);
  if (out.status == SolveStatus::MaxIterations) out.message.assign("iteration limit");
}

}  // namespace structured

StructuredMpcSolver::StructuredMpcSolver(StructuredOptions options)
    : options_(options), work_(std::make_unique<StructuredWorkspace>()) {}

StructuredMpcSolver::~StructuredMpcSolver() = default;

void StructuredMpcSolver::reserve(int horizon) const {
  if (static_cast<int>(work_->stages.size()) < horizon) work_->stages.resize(static_cast<std::size_t>(horizon));
}

void StructuredMpcSolver::solve_into(const MpcProblem& problem, const WarmStart& warm, SolveResult& out) const {
  if (const std::string bad = validate_problem(problem); !bad.empty()) {
    out = {};
    out.message = "invalid problem: " + bad;
    return;
  }
  structured::run(problem, warm, options_, *work_, out);
}

SolveResult StructuredMpcSolver::solve(const MpcProblem& problem, const WarmStart& warm) const {
  SolveResult out;
  solve_into(problem, warm, out);
  return out;
}

}  // namespace zimp::controller
