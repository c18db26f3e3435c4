// The Newton step of the structured solver as a Riccati recursion over the stages
// (structured_workspace.hpp has the system): the factorisation once an iteration, then one
// backward and one forward pass for each right-hand side (Mehrotra's predictor and corrector
// share the factorisation).

#include <array>
#include <cmath>

#include "structured_internal.hpp"
#include "structured_kernels.hpp"

namespace zimp::controller::structured {
namespace {

// y -= sum over the block's W columns q of s[q] x[q] (n entries; the columns never overlap, so
// the compiler vectorises it). Four columns at a time: each pass over y does four times the work
// of a rank-one update, and at these lengths (1 to 37) the passes' set-up is what costs.
template <int W>
inline void subtract_block(double* __restrict y, const double* const* x, const double* s, int n) {
  for (int i = 0; i < n; ++i) {
    double sum = s[0] * x[0][i];
    for (int q = 1; q < W; ++q) sum += s[q] * x[q][i];
    y[i] -= sum;
  }
}

inline void subtract_block(int width, double* __restrict y, const double* const* x, const double* s, int n) {
  switch (width) {
    case 4: return subtract_block<4>(y, x, s, n);
    case 3: return subtract_block<3>(y, x, s, n);
    case 2: return subtract_block<2>(y, x, s, n);
    default: return subtract_block<1>(y, x, s, n);
  }
}

// Cholesky on the first m columns of the lower triangle of the n x n matrix w, in place: L_uu
// and L_xu, and the trailing block becomes its Schur complement; the pivots' reciprocals into
// inv_pivot. Right-looking over blocks of four pivot columns (left-looking inside a block), in
// plain loops over contiguous columns: at these sizes (n <= 31 for the SRBD, 37 for the ARMPC)
// Eigen's per-expression set-up costs more than the arithmetic. A pivot that falls below 1e-13
// of its own diagonal entry is raised to that: in exact arithmetic G = Rt + B' P B is positive
// definite (Rt holds the input cost and the barrier), so such a pivot is cancellation, and the
// floor keeps the step finite. The floor is per column because G's diagonal spans twenty decades
// near the end (1e-5 force weights beside 1e15 barrier terms of active bounds).
bool partial_cholesky(MatWW& w, int n, int m, VecU& inv_pivot) {
  constexpr int kBlock = 4;
  double* const a = w.data();
  const Eigen::Index ld = w.outerStride();
  inv_pivot.resize(m);
  std::array<double, kMaxU> floor{};
  for (int j = 0; j < m; ++j) floor[static_cast<std::size_t>(j)] = 1e-13 * std::abs(a[j + j * ld]);
  for (int j = 0; j < m; j += kBlock) {
    const int width = std::min(kBlock, m - j);
    std::array<const double*, kBlock> cols{};
    std::array<double, kBlock> scale{};
    for (int p = j; p < j + width; ++p) {
      double* const cp = a + p * ld;
      for (int q = j; q < p; ++q) {  // the block's earlier columns, on this one
        cols[static_cast<std::size_t>(q - j)] = a + q * ld + p;
        scale[static_cast<std::size_t>(q - j)] = a[p + q * ld];
      }
      if (p > j) subtract_block(p - j, cp + p, cols.data(), scale.data(), n - p);
      const double entry = cp[p];
      if (!std::isfinite(entry)) return false;
      const double pivot = std::sqrt(std::max(entry, std::max(floor[static_cast<std::size_t>(p)], 1e-300)));
      cp[p] = pivot;
      inv_pivot[p] = 1.0 / pivot;
      for (int i = p + 1; i < n; ++i) cp[i] *= inv_pivot[p];
    }
    for (int c = j + width; c < n; ++c) {  // the trailing columns, by the whole block at once
      for (int q = 0; q < width; ++q) {
        cols[static_cast<std::size_t>(q)] = a + (j + q) * ld + c;
        scale[static_cast<std::size_t>(q)] = a[c + (j + q) * ld];
      }
      subtract_block(width, a + c * ld + c, cols.data(), scale.data(), n - c);
    }
  }
  return true;
}

void mirror_lower(MatXX& p) {
  const int n = static_cast<int>(p.rows());
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) p(j, i) = p(i, j);
  }
}

template <typename Ineq>
void set_sigma(Ineq& q, int n) {
  for (int i = 0; i < n; ++i) {
    q.inv_t[i] = q.mask[i] / q.t[i];  // one division an inequality and iteration; products after
    q.sigma[i] = q.lam[i] * q.inv_t[i];
  }
}

}  // namespace

// W's blocks below G: L' = A' P B (+ Dx' Sigma Du) and Qt + A' P A (+ Dx' Sigma Dx), with G's
// B' P B on the way. For A = I + E whose entries read and write apart (the SRBD's), P B goes
// straight into its block and A' acts in place (no copies); else through the stage's scratch.
void fill_state_blocks(Stage& g, const Stage& prev, int nx, MatWW& f) {
  const int m = g.m, mf = m - 1;
  auto guu = f.topLeftCorner(m, m);
  auto wxu = f.block(m, 0, nx, m);
  auto wxx = f.bottomRightCorner(nx, nx);
  if (g.a_sparse.in_place) {
    p_times_b(g, g.p_mat, mf, wxu.leftCols(mf));
    add_b_transpose_times_lower(g, wxu.leftCols(mf), mf, guu);
    add_e_transpose_times_in_place(g, wxu.leftCols(mf));
    wxx = g.p_mat;
    add_times_e_in_place(g, wxx);
    add_e_transpose_times_in_place(g, wxx);
  } else {
    g.pb.resize(nx, mf);
    p_times_b(g, g.p_mat, mf, g.pb);
    add_b_transpose_times_lower(g, g.pb, mf, guu);
    a_transpose_times(g, g.pb, wxu.leftCols(mf));
    g.pa.resize(nx, nx);
    times_a(g.p_mat, g, g.pa);
    a_transpose_times_lower(g, g.pa, wxx);
  }
  wxu.col(mf).setZero();  // the slack
  wxx.diagonal() += prev.hx;  // the cost on x_k, held by the stage before
  if (prev.has_hxx) wxx.triangularView<Eigen::Lower>() += prev.hxx;
  if (g.rows_on_state) add_dx_weighted_products(g, g.rows.sigma, wxu, wxx);
}

bool factor_newton(Workspace& w) {
  const int n = w.horizon, nx = w.nx;
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    set_sigma(g.box_lo, g.m);
    set_sigma(g.box_hi, g.m);
    set_sigma(g.rows, g.ng);
  }
  Stage& last = w.stages[static_cast<std::size_t>(n - 1)];
  last.p_mat.setZero(nx, nx);
  last.p_mat.diagonal() = last.hx;  // x_N: its cost only, no rows after it
  if (last.has_hxx) last.p_mat += last.hxx;

  for (int k = n - 1; k >= 0; --k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const int m = g.m, mf = m - 1;  // the slack, last, has a zero column in B
    const int size = k > 0 ? m + nx : m;  // x_0 is given: stage 0 needs G alone
    MatWW& f = g.factor;
    f.resize(size, size);
    // W's lower triangle (structured_workspace.hpp). G's top-left block first.
    auto guu = f.topLeftCorner(m, m);
    guu.setZero();
    guu.diagonal() = g.hu + g.box_lo.sigma + g.box_hi.sigma;
    add_du_weighted_gram_lower(g, g.rows.sigma, f);
    if (k == 0) {
      g.pb.resize(nx, mf);
      p_times_b(g, g.p_mat, mf, g.pb);
      add_b_transpose_times_lower(g, g.pb, mf, guu);
    } else {
      const Stage& prev = w.stages[static_cast<std::size_t>(k - 1)];
      fill_state_blocks(g, prev, nx, f);
    }
    if (!partial_cholesky(f, size, m, g.inv_pivot)) return false;
    if (k == 0) break;
    // The Schur complement left in the trailing block is P_k, held by the stage before.
    Stage& prev = w.stages[static_cast<std::size_t>(k - 1)];
    prev.p_mat = f.bottomRightCorner(nx, nx);
    mirror_lower(prev.p_mat);
  }
  return true;
}

namespace {

// What the eliminated inequalities add to the LQ gradient: w = (rc + lam r) / t.
template <typename Ineq>
void set_w(Ineq& q, int n) {
  for (int i = 0; i < n; ++i) q.w[i] = (q.rc[i] + q.lam[i] * q.r[i]) * q.inv_t[i];
}

// The inequalities' direction from the primal one: dt from the linearised constraint, dlam
// from the linearised complementarity  lam dt + t dlam = -rc.
template <typename Ineq>
void recover(Ineq& q, int n) {
  for (int i = 0; i < n; ++i) q.dlam[i] = -(q.rc[i] + q.lam[i] * q.dt[i]) * q.inv_t[i];
}

}  // namespace

void solve_newton(Workspace& w, bool with_multipliers) {
  const int n = w.horizon, nx = w.nx;
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    set_w(g.box_lo, g.m);
    set_w(g.box_hi, g.m);
    set_w(g.rows, g.ng);
    g.rho_u = g.r_u + g.box_lo.w - g.box_hi.w;
    add_du_transpose_times(g, g.rows.w, 1.0, g.rho_u);
  }
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    g.rho_x = g.r_x;
    if (k + 1 < n) {
      const Stage& next = w.stages[static_cast<std::size_t>(k + 1)];
      if (next.rows_on_state) add_dx_transpose_times(next, next.rows.w, 1.0, g.rho_x);
    }
  }

  // Backward: p_k, and y = chol^{-1} h with h = rho_u + B' (P r_pi + p).
  w.stages[static_cast<std::size_t>(n - 1)].p_vec = w.stages[static_cast<std::size_t>(n - 1)].rho_x;
  for (int k = n - 1; k >= 0; --k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const int mf = g.m - 1;
    const Eigen::Index ld = g.factor.outerStride();
    g.tmp_x = g.p_vec;
    if (w.dynamics_residual_present) gemv(g.p_mat.data(), g.p_mat.outerStride(), nx, nx, g.r_pi.data(), 1.0, g.tmp_x.data());
    g.y = g.rho_u;
    b_transpose_times_add(g, mf, g.tmp_x.data(), g.y.data());
    solve_lower(g.factor.data(), ld, g.inv_pivot.data(), g.m, g.y.data());
    if (k == 0) break;
    Stage& prev = w.stages[static_cast<std::size_t>(k - 1)];
    prev.p_vec = prev.rho_x;
    add_a_transpose_times(g, g.tmp_x, prev.p_vec);
    gemv(g.factor.data() + g.m, ld, nx, g.m, g.y.data(), -1.0, prev.p_vec.data());  // L_xu y
  }

  // Forward: du_k = -chol^{-T} (v dx_k + y), dx_{k+1} = A dx_k + B du_k + r_pi, dpi = P dx + p.
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const int mf = g.m - 1;
    const VecX* dx_prev = k > 0 ? &w.stages[static_cast<std::size_t>(k - 1)].dx_dir : nullptr;
    const Eigen::Index ld = g.factor.outerStride();
    g.du_dir = -g.y;
    if (dx_prev != nullptr) gemv_transposed(g.factor.data() + g.m, ld, nx, g.m, dx_prev->data(), -1.0, g.du_dir.data());
    solve_lower_transposed(g.factor.data(), ld, g.inv_pivot.data(), g.m, g.du_dir.data());
    if (dx_prev != nullptr) {
      a_times(g, *dx_prev, g.dx_dir);
      g.dx_dir += g.r_pi;
    } else {
      g.dx_dir = g.r_pi;
    }
    b_times_add(g, mf, g.du_dir.data(), g.dx_dir.data());
    if (with_multipliers) {
      g.dpi_dir = g.p_vec;
      gemv(g.p_mat.data(), g.p_mat.outerStride(), nx, nx, g.dx_dir.data(), 1.0, g.dpi_dir.data());
    }

    // Inequalities: rows (Dx dx_k + Du du + r), then the box (+-du + r).
    du_times(g, g.du_dir, g.rows.dt);
    g.rows.dt += g.rows.r;
    if (dx_prev != nullptr && g.rows_on_state) add_dx_times(g, *dx_prev, g.rows.dt);
    g.box_lo.dt = g.box_lo.mask.cwiseProduct(g.du_dir + g.box_lo.r);
    g.box_hi.dt = g.box_hi.mask.cwiseProduct(g.box_hi.r - g.du_dir);
    recover(g.rows, g.ng);
    recover(g.box_lo, g.m);
    recover(g.box_hi, g.m);
  }
}

}  // namespace zimp::controller::structured
