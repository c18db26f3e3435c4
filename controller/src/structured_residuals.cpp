// Residuals of the structured solver's KKT conditions, and the infeasibility certificates that
// are read off them. The Lagrangian behind the signs:
//   L = f + sum_k pi_k' (A_k x_k + B_k u_k + c_k - x_{k+1})
//         - lam_rows' (Dx x + Du u - d) - lam_lo' (u - lo) - lam_hi' (hi - u)

#include <algorithm>
#include <cmath>

#include "structured_internal.hpp"
#include "structured_kernels.hpp"

namespace zimp::controller::structured {
namespace {

template <typename V>
double inf_norm(const V& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

const VecX& state_before(const Workspace& w, int k) { return k == 0 ? w.x0 : w.stages[static_cast<std::size_t>(k - 1)].x; }

}  // namespace

Residuals compute_residuals(Workspace& w) {
  Residuals res;
  const int n = w.horizon;
  double gap = 0.0;
  bool dynamics_exact = true;
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const VecX& x_prev = state_before(w, k);
    const int mf = g.m - 1;  // the slack's column of B is zero
    a_times(g, x_prev, g.r_pi);
    g.r_pi += g.c - g.x;
    b_times_add(g, mf, g.u.data(), g.r_pi.data());

    g.r_u = g.hu.cwiseProduct(g.u) + g.gu - g.box_lo.lam + g.box_hi.lam;
    b_transpose_times_add(g, mf, g.pi.data(), g.r_u.data());
    add_du_transpose_times(g, g.rows.lam, -1.0, g.r_u);

    g.r_x = g.hx.cwiseProduct(g.x) + g.gx - g.pi;
    if (g.has_hxx) gemv(g.hxx.data(), g.hxx.outerStride(), w.nx, w.nx, g.x.data(), 1.0, g.r_x.data());
    if (k + 1 < n) {
      const Stage& next = w.stages[static_cast<std::size_t>(k + 1)];
      add_a_transpose_times(next, next.pi, g.r_x);
      if (next.rows_on_state) add_dx_transpose_times(next, next.rows.lam, -1.0, g.r_x);
    }

    du_times(g, g.u, g.rows.r);
    g.rows.r -= g.d + g.rows.t;
    if (g.rows_on_state) add_dx_times(g, x_prev, g.rows.r);
    g.box_lo.r = g.box_lo.mask.cwiseProduct(g.u - g.lo - g.box_lo.t);
    g.box_hi.r = g.box_hi.mask.cwiseProduct(g.hi - g.u - g.box_hi.t);

    res.stationarity = std::max({res.stationarity, inf_norm(g.r_u), inf_norm(g.r_x)});
    res.dynamics = std::max(res.dynamics, inf_norm(g.r_pi));
    dynamics_exact = dynamics_exact && (g.r_pi.cwiseAbs().array() <= 1e-14 * (1.0 + w.data_scale)).all();
    res.inequality = std::max({res.inequality, inf_norm(g.rows.r), inf_norm(g.box_lo.r), inf_norm(g.box_hi.r)});
    gap += g.rows.t.dot(g.rows.lam) + g.box_lo.t.cwiseProduct(g.box_lo.mask).dot(g.box_lo.lam) +
           g.box_hi.t.cwiseProduct(g.box_hi.mask).dot(g.box_hi.lam);
    if (g.ng > 0) res.largest_product = std::max(res.largest_product, g.rows.t.cwiseProduct(g.rows.lam).maxCoeff());
    res.largest_product = std::max({res.largest_product, g.box_lo.t.cwiseProduct(g.box_lo.lam).cwiseProduct(g.box_lo.mask).maxCoeff(),
                                    g.box_hi.t.cwiseProduct(g.box_hi.lam).cwiseProduct(g.box_hi.mask).maxCoeff()});
  }
  res.gap = w.inequalities > 0 ? gap / w.inequalities : 0.0;
  // The iterate starts on the dynamics and every Newton step keeps it there up to rounding: the
  // Newton system's dynamics residual term is then left out (saves a product a stage).
  w.dynamics_residual_present = !dynamics_exact;
  return res;
}

// Farkas: if multipliers (pi, lam >= 0) make the constraint part of the Lagrangian independent of
// every variable while its constant part is positive, no point satisfies the constraints.
// Diverging multipliers of an interior-point method point along such a certificate.
const char* primal_infeasibility(const Workspace& w) {
  const int n = w.horizon;
  double scale = 0.0;
  for (int k = 0; k < n; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    scale = std::max({scale, inf_norm(g.pi), inf_norm(g.rows.lam), inf_norm(g.box_lo.lam), inf_norm(g.box_hi.lam)});
  }
  if (!(scale > 1e6 * std::max(1.0, w.data_scale))) return nullptr;  // multipliers of a solvable problem
  double op = 0.0, value = 0.0;
  for (int k = 0; k < n; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    // The constraint part of the stationarity residual is r minus the cost gradient.
    op = std::max(op, inf_norm(g.r_u - g.hu.cwiseProduct(g.u) - g.gu));
    VecX cost_gradient = g.hx.cwiseProduct(g.x) + g.gx;
    if (g.has_hxx) gemv(g.hxx.data(), g.hxx.outerStride(), w.nx, w.nx, g.x.data(), 1.0, cost_gradient.data());
    op = std::max(op, inf_norm(g.r_x - cost_gradient));
    value += g.rows.lam.dot(g.d) + g.box_lo.lam.cwiseProduct(g.box_lo.mask).dot(g.lo) -
             g.box_hi.lam.cwiseProduct(g.box_hi.mask).dot(g.hi) + g.pi.dot(g.c);
    if (k == 0) value += g.pi.dot(g.a * w.x0);
  }
  op /= scale;
  value /= scale;
  if (value > 1e-6 && op < 1e-6 * value) return "primal infeasible: the hard rows and bounds cannot all hold";
  return nullptr;
}

// A direction along which the iterate has run away: no curvature, dynamics and inequalities
// kept, the cost falling.
const char* dual_infeasibility(const Workspace& w) {
  const int n = w.horizon;
  double scale = 0.0;
  for (int k = 0; k < n; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    scale = std::max({scale, inf_norm(g.u), inf_norm(g.x)});
  }
  if (!(scale > 1e9 * std::max(1.0, w.data_scale))) return nullptr;
  double curvature = 0.0, dynamics = 0.0, rows = 0.0, slope = 0.0;
  for (int k = 0; k < n; ++k) {
    const Stage& g = w.stages[static_cast<std::size_t>(k)];
    const VecX& x_prev = state_before(w, k);
    VecX state_curvature = g.hx.cwiseProduct(g.x);
    if (g.has_hxx) gemv(g.hxx.data(), g.hxx.outerStride(), w.nx, w.nx, g.x.data(), 1.0, state_curvature.data());
    curvature = std::max({curvature, inf_norm(g.hu.cwiseProduct(g.u)), inf_norm(state_curvature)});
    dynamics = std::max(dynamics, inf_norm(g.a * (k == 0 ? VecX::Zero(w.nx) : x_prev) + g.b * g.u - g.x));
    if (g.ng > 0) rows = std::min(rows, (g.du * g.u + (g.rows_on_state ? VecG(g.dx * x_prev) : VecG::Zero(g.ng))).minCoeff());
    for (int i = 0; i < g.m; ++i) {
      if (g.box_lo.mask[i] != 0.0) rows = std::min(rows, g.u[i]);
      if (g.box_hi.mask[i] != 0.0) rows = std::min(rows, -g.u[i]);
    }
    slope += g.gu.dot(g.u) + g.gx.dot(g.x);
  }
  const double tol = 1e-6 * scale;
  if (curvature < tol && dynamics < tol && rows > -tol && slope < -tol) return "dual infeasible: the cost falls without bound";
  return nullptr;
}

}  // namespace zimp::controller::structured
