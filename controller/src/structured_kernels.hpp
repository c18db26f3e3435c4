#pragma once
// The structured solver's products with a stage's A and rows, each through the sparsity found at
// load time when there is any (structured_workspace.hpp): SparseColumns for A, RowPattern for Du and Dx.
// Dense Eigen products otherwise.

#include <array>

#include "structured_workspace.hpp"

namespace zimp::controller::structured {

// ---- small dense kernels on column-major storage (leading dimension ld) ----
// At the solver's sizes (12 to 31) Eigen's general product kernels spend more on set-up than on
// arithmetic (a 12 x 12 matrix-vector product took ~900 instructions, these loops ~150).

// y += s x over n entries (the compiler vectorises it: no overlap). The state sizes of the SRBD
// (12) and the ARMPC (18) get a loop of fixed length, unrolled without a prologue or a tail.
template <int N>
inline void axpy_fixed(double* __restrict y, const double* __restrict x, double s) {
  for (int i = 0; i < N; ++i) y[i] += s * x[i];
}
inline void axpy(double* __restrict y, const double* __restrict x, double s, int n) {
  if (n == 12) return axpy_fixed<12>(y, x, s);
  if (n == 18) return axpy_fixed<18>(y, x, s);
  for (int i = 0; i < n; ++i) y[i] += s * x[i];
}

// Two running sums (even and odd entries): the compiler keeps them in one vector register.
template <int N>
inline double dot_fixed(const double* a, const double* b) {
  double even = 0.0, odd = 0.0;
  for (int i = 0; i + 1 < N; i += 2) {
    even += a[i] * b[i];
    odd += a[i + 1] * b[i + 1];
  }
  if constexpr (N % 2 == 1) even += a[N - 1] * b[N - 1];
  return even + odd;
}
inline double dot(const double* a, const double* b, int n) {
  if (n == 12) return dot_fixed<12>(a, b);
  if (n == 18) return dot_fixed<18>(a, b);
  double even = 0.0, odd = 0.0;
  int i = 0;
  for (; i + 1 < n; i += 2) {
    even += a[i] * b[i];
    odd += a[i + 1] * b[i + 1];
  }
  if (i < n) even += a[i] * b[i];
  return even + odd;
}

// Four dot products against one vector b at once, each summed as dot() sums it (even and odd
// entries apart, then together): the same bits, b loaded once for the four and four independent
// chains of additions in flight instead of one.
template <int N>
inline void dot4_fixed(const double* const* a, const double* b, double* out) {
  double even[4] = {0.0, 0.0, 0.0, 0.0}, odd[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i + 1 < N; i += 2) {
    for (int q = 0; q < 4; ++q) {
      even[q] += a[q][i] * b[i];
      odd[q] += a[q][i + 1] * b[i + 1];
    }
  }
  if constexpr (N % 2 == 1) {
    for (int q = 0; q < 4; ++q) even[q] += a[q][N - 1] * b[N - 1];
  }
  for (int q = 0; q < 4; ++q) out[q] = even[q] + odd[q];
}

// y += alpha A x, A rows x cols: column by column, as axpys; for the SRBD's 12 states y stays in
// six registers across the columns (the same additions in the same order). Not for the ARMPC's
// 18: nine accumulators and the loads spill, and its solves took 7 % longer.
template <int N>
inline void gemv_fixed(const double* a, Eigen::Index ld, int cols, const double* x, double alpha, double* __restrict y) {
  double sum[N];
  for (int i = 0; i < N; ++i) sum[i] = y[i];
  for (int c = 0; c < cols; ++c) {
    const double s = alpha * x[c];
    const double* ac = a + c * ld;
    for (int i = 0; i < N; ++i) sum[i] += s * ac[i];
  }
  for (int i = 0; i < N; ++i) y[i] = sum[i];
}
inline void gemv(const double* a, Eigen::Index ld, int rows, int cols, const double* x, double alpha, double* __restrict y) {
  if (rows == 12) return gemv_fixed<12>(a, ld, cols, x, alpha, y);
  for (int c = 0; c < cols; ++c) axpy(y, a + c * ld, alpha * x[c], rows);
}

// y += alpha A' x, A rows x cols: a dot product a column, four at a time for 12 rows
inline void gemv_transposed(const double* a, Eigen::Index ld, int rows, int cols, const double* x, double alpha, double* __restrict y) {
  int c = 0;
  if (rows == 12) {
    for (; c + 4 <= cols; c += 4) {
      const double* columns[4] = {a + c * ld, a + (c + 1) * ld, a + (c + 2) * ld, a + (c + 3) * ld};
      double d[4];
      dot4_fixed<12>(columns, x, d);
      for (int q = 0; q < 4; ++q) y[c + q] += alpha * d[q];
    }
  }
  for (; c < cols; ++c) y[c] += alpha * dot(a + c * ld, x, rows);
}

// y = L^-1 y and y = L^-T y for the lower triangle L of the leading n x n block, given the
// reciprocals of its diagonal (a division is several times the latency of a multiplication, and
// these loops are a chain of them)
inline void solve_lower(const double* l, Eigen::Index ld, const double* inv_diagonal, int n, double* y) {
  for (int j = 0; j < n; ++j) {
    y[j] *= inv_diagonal[j];
    axpy(y + j + 1, l + j * ld + j + 1, -y[j], n - j - 1);
  }
}
inline void solve_lower_transposed(const double* l, Eigen::Index ld, const double* inv_diagonal, int n, double* y) {
  for (int j = n - 1; j >= 0; --j) y[j] = (y[j] - dot(l + j * ld + j + 1, y + j + 1, n - j - 1)) * inv_diagonal[j];
}

// ---- B through its column pattern ----

// y += B(:, 0..cols) u (dense columns of fixed length beat gathering B's non-zeros here)
inline void b_times_add(const Stage& g, int cols, const double* u, double* __restrict y) {
  gemv(g.b.data(), g.b.outerStride(), static_cast<int>(g.b.rows()), cols, u, 1.0, y);
}

// y(0..cols) += B(:, 0..cols)' x
inline void b_transpose_times_add(const Stage& g, int cols, const double* x, double* __restrict y) {
  gemv_transposed(g.b.data(), g.b.outerStride(), static_cast<int>(g.b.rows()), cols, x, 1.0, y);
}

// y = sum over e of s[e] x[e] (n entries each), added from zero in e's order: the bits of zeroing
// y and adding the terms one axpy at a time, with y kept in registers across the terms (the
// SRBD's 12 states: six of them) instead of loaded and stored once a term (18: as gemv).
template <int N>
inline void combine_fixed(double* __restrict y, const double* const* x, const double* s, int terms) {
  double sum[N];
  for (int i = 0; i < N; ++i) sum[i] = 0.0;
  for (int e = 0; e < terms; ++e) {
    const double* xe = x[e];
    const double se = s[e];
    for (int i = 0; i < N; ++i) sum[i] += se * xe[i];
  }
  for (int i = 0; i < N; ++i) y[i] = sum[i];
}
inline void combine(double* __restrict y, const double* const* x, const double* s, int terms, int n) {
  if (n == 12) return combine_fixed<12>(y, x, s, terms);
  for (int i = 0; i < n; ++i) y[i] = 0.0;
  for (int e = 0; e < terms; ++e) axpy(y, x[e], s[e], n);
}

// out = P B(:, 0..cols) (nx x cols, `out` of that size) for a symmetric P: each column the
// combination of P's columns that B's non-zeros pick
template <typename Out>
void p_times_b(const Stage& g, const MatXX& p, int cols, Out&& out) {
  const int nx = static_cast<int>(p.rows());
  std::array<const double*, kMaxX> columns{};
  std::array<double, kMaxX> scales{};
  for (int j = 0; j < cols; ++j) {
    const auto& rows = g.b_pattern.row[static_cast<std::size_t>(j)];
    const int terms = g.b_pattern.count[static_cast<std::size_t>(j)];
    for (int e = 0; e < terms; ++e) {
      columns[static_cast<std::size_t>(e)] = p.col(rows[static_cast<std::size_t>(e)]).data();
      scales[static_cast<std::size_t>(e)] = g.b(rows[static_cast<std::size_t>(e)], j);
    }
    combine(out.col(j).data(), columns.data(), scales.data(), terms, nx);
  }
}

// lower triangle of G(0..cols, 0..cols) += B' (P B), by dot products of contiguous columns
// (cheaper than gathering B's non-zeros at these lengths), four rows of a column at a time for
// the SRBD's 12 states
template <typename In, typename Out>
void add_b_transpose_times_lower(const Stage& g, const In& pb, int cols, Out& out) {
  const int nx = static_cast<int>(pb.rows());
  const Eigen::Index ldb = g.b.outerStride(), ldp = pb.outerStride(), ldo = out.outerStride();
  const double* b = g.b.data();
  const double* p = pb.data();
  double* o = out.data();
  for (int j = 0; j < cols; ++j) {
    const double* pj = p + j * ldp;
    double* oj = o + j * ldo;
    int i = j;
    if (nx == 12) {
      for (; i + 4 <= cols; i += 4) {
        const double* b_columns[4] = {b + i * ldb, b + (i + 1) * ldb, b + (i + 2) * ldb, b + (i + 3) * ldb};
        double d[4];
        dot4_fixed<12>(b_columns, pj, d);
        for (int q = 0; q < 4; ++q) oj[i + q] += d[q];
      }
    }
    for (; i < cols; ++i) oj[i] += dot(b + i * ldb, pj, nx);
  }
}

// M += M E (columns) and M += E' M (rows), in place: only when E's entries allow it (in_place).
template <typename M>
void add_times_e_in_place(const Stage& g, M&& m) {
  const IdentityPlusSparse& s = g.a_sparse;
  const int rows = static_cast<int>(m.rows());
  for (int e = 0; e < s.count; ++e) axpy(m.col(s.col[e]).data(), m.col(s.row[e]).data(), s.value[e], rows);
}
template <typename M>
void add_e_transpose_times_in_place(const Stage& g, M&& m) {
  const IdentityPlusSparse& s = g.a_sparse;
  const int cols = static_cast<int>(m.cols());
  const Eigen::Index ld = m.outerStride();
  double* d = m.data();
  // Row by row (an entry's row of M across the columns): the index and value loaded once an
  // entry rather than once an entry and column; each element gets its terms in E's order, as
  // column by column would add them. `to` and `from` never meet (in_place).
  for (int e = 0; e < s.count; ++e) {
    double* __restrict to = d + s.col[e];
    const double* from = d + s.row[e];
    const double v = s.value[e];
    for (int c = 0; c < cols; ++c) to[c * ld] += v * from[c * ld];
  }
}

// Finds whether A is the identity plus a few entries (at most a sixth of A off the diagonal)
// and each row's non-zero columns.
inline void find_sparsity(Stage& g, int nx) {
  IdentityPlusSparse& s = g.a_sparse;
  s.used = true;
  s.count = 0;
  for (int j = 0; j < nx && s.used; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double v = g.a(i, j);
      if (i == j) {
        s.used = s.used && v == 1.0;
      } else if (v != 0.0) {
        const auto e = static_cast<std::size_t>(s.count++);
        s.row[e] = i;
        s.col[e] = j;
        s.value[e] = v;
      }
    }
  }
  s.used = s.used && 6 * s.count <= nx * nx;
  s.in_place = s.used;
  for (int a = 0; a < s.count && s.in_place; ++a) {
    for (int b = 0; b < s.count; ++b) s.in_place = s.in_place && s.row[a] != s.col[b];
  }
  for (int j = 0; j < g.m; ++j) {
    int c = 0;
    for (int i = 0; i < nx; ++i) {
      if (g.b(i, j) != 0.0) g.b_pattern.row[static_cast<std::size_t>(j)][static_cast<std::size_t>(c++)] = i;
    }
    g.b_pattern.count[static_cast<std::size_t>(j)] = c;
  }
  for (int r = 0; r < g.ng; ++r) {
    int c = 0;
    for (int j = 0; j < g.m; ++j) {
      if (g.du(r, j) != 0.0) g.du_pattern.column[static_cast<std::size_t>(r)][static_cast<std::size_t>(c++)] = j;
    }
    g.du_pattern.count[static_cast<std::size_t>(r)] = c;
    c = 0;
    for (int j = 0; j < nx; ++j) {
      if (g.dx(r, j) != 0.0) g.dx_pattern.column[static_cast<std::size_t>(r)][static_cast<std::size_t>(c++)] = j;
    }
    g.dx_pattern.count[static_cast<std::size_t>(r)] = c;
  }
}

// out = A x
inline void a_times(const Stage& g, const VecX& x, VecX& out) {
  if (!g.a_sparse.used) {
    out.noalias() = g.a * x;
    return;
  }
  const IdentityPlusSparse& s = g.a_sparse;
  out = x;
  for (int e = 0; e < s.count; ++e) out[s.row[e]] += s.value[e] * x[s.col[e]];
}

// out += A' y
inline void add_a_transpose_times(const Stage& g, const VecX& y, VecX& out) {
  if (!g.a_sparse.used) {
    out.noalias() += g.a.transpose() * y;
    return;
  }
  const IdentityPlusSparse& s = g.a_sparse;
  out += y;
  for (int e = 0; e < s.count; ++e) out[s.col[e]] += s.value[e] * y[s.row[e]];
}

// out = M A, for M with nx columns and `out` already of M's size
template <typename In, typename Out>
void times_a(const In& m, const Stage& g, Out& out) {
  if (!g.a_sparse.used) {
    out.noalias() = m * g.a;
    return;
  }
  const IdentityPlusSparse& s = g.a_sparse;
  out = m;
  const int rows = static_cast<int>(m.rows());
  for (int e = 0; e < s.count; ++e) axpy(out.col(s.col[e]).data(), m.col(s.row[e]).data(), s.value[e], rows);
}

// out = A' X, for X with nx rows and `out` already of X's size (raw columns: the copy and E's few
// entries cost less than Eigen's per-coefficient block indexing, 3.6k instructions a stage)
template <typename In, typename Out>
void a_transpose_times(const Stage& g, const In& x, Out&& out) {
  if (!g.a_sparse.used) {
    out.noalias() = g.a.transpose() * x;
    return;
  }
  const IdentityPlusSparse& s = g.a_sparse;
  const int rows = static_cast<int>(x.rows()), cols = static_cast<int>(x.cols());
  const Eigen::Index ldx = x.outerStride(), ldo = out.outerStride();
  const double* xd = x.data();
  double* od = out.data();
  for (int c = 0; c < cols; ++c) {
    const double* xc = xd + c * ldx;
    double* oc = od + c * ldo;
    for (int i = 0; i < rows; ++i) oc[i] = xc[i];
    for (int e = 0; e < s.count; ++e) oc[s.col[e]] += s.value[e] * xc[s.row[e]];
  }
}

// out = A' X, the lower triangle only (the result is symmetric: A' P A); `out` of X's size
template <typename Out>
void a_transpose_times_lower(const Stage& g, const MatXX& x, Out&& out) {
  if (!g.a_sparse.used) {
    out.template triangularView<Eigen::Lower>() = g.a.transpose() * x;
    return;
  }
  a_transpose_times(g, x, out);  // E has a few entries: the whole product costs little more
}

// out = Du u (the rows' input part)
inline void du_times(const Stage& g, const VecU& u, VecG& out) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& cols = g.du_pattern.column[static_cast<std::size_t>(r)];
    double sum = 0.0;
    for (int c = 0; c < g.du_pattern.count[static_cast<std::size_t>(r)]; ++c) sum += g.du(r, cols[static_cast<std::size_t>(c)]) * u[cols[static_cast<std::size_t>(c)]];
    out[r] = sum;
  }
}

// out += scale * Du' y
inline void add_du_transpose_times(const Stage& g, const VecG& y, double scale, VecU& out) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& cols = g.du_pattern.column[static_cast<std::size_t>(r)];
    const double yr = scale * y[r];
    for (int c = 0; c < g.du_pattern.count[static_cast<std::size_t>(r)]; ++c) out[cols[static_cast<std::size_t>(c)]] += g.du(r, cols[static_cast<std::size_t>(c)]) * yr;
  }
}

// lower triangle of out += Du' diag(sigma) Du (the top-left m x m block of out)
template <typename Out>
void add_du_weighted_gram_lower(const Stage& g, const VecG& sigma, Out& out) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& cols = g.du_pattern.column[static_cast<std::size_t>(r)];
    const int n = g.du_pattern.count[static_cast<std::size_t>(r)];
    for (int a = 0; a < n; ++a) {
      const int ca = cols[static_cast<std::size_t>(a)];
      const double da = sigma[r] * g.du(r, ca);
      for (int b = 0; b < n; ++b) {
        const int cb = cols[static_cast<std::size_t>(b)];
        if (cb <= ca) out(ca, cb) += da * g.du(r, cb);  // columns are ascending: the lower part
      }
    }
  }
}

// out += Dx x (the rows' state part)
inline void add_dx_times(const Stage& g, const VecX& x, VecG& out) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& cols = g.dx_pattern.column[static_cast<std::size_t>(r)];
    for (int c = 0; c < g.dx_pattern.count[static_cast<std::size_t>(r)]; ++c) out[r] += g.dx(r, cols[static_cast<std::size_t>(c)]) * x[cols[static_cast<std::size_t>(c)]];
  }
}

// out += scale * Dx' y
inline void add_dx_transpose_times(const Stage& g, const VecG& y, double scale, VecX& out) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& cols = g.dx_pattern.column[static_cast<std::size_t>(r)];
    const double yr = scale * y[r];
    for (int c = 0; c < g.dx_pattern.count[static_cast<std::size_t>(r)]; ++c) out[cols[static_cast<std::size_t>(c)]] += g.dx(r, cols[static_cast<std::size_t>(c)]) * yr;
  }
}

// What the rows add to W's state blocks: wxu += Dx' diag(sigma) Du and the lower triangle of
// wxx += Dx' diag(sigma) Dx, over the patterns (dense, these shapes go through Eigen's blocked
// GEMM with its packing).
template <typename Xu, typename Xx>
void add_dx_weighted_products(const Stage& g, const VecG& sigma, Xu&& wxu, Xx&& wxx) {
  for (int r = 0; r < g.ng; ++r) {
    const auto& xcols = g.dx_pattern.column[static_cast<std::size_t>(r)];
    const int nxr = g.dx_pattern.count[static_cast<std::size_t>(r)];
    if (nxr == 0) continue;
    const auto& ucols = g.du_pattern.column[static_cast<std::size_t>(r)];
    const int nur = g.du_pattern.count[static_cast<std::size_t>(r)];
    for (int a = 0; a < nxr; ++a) {
      const int ca = xcols[static_cast<std::size_t>(a)];
      const double da = sigma[r] * g.dx(r, ca);
      for (int b = 0; b < nur; ++b) wxu(ca, ucols[static_cast<std::size_t>(b)]) += da * g.du(r, ucols[static_cast<std::size_t>(b)]);
      for (int b = 0; b < nxr; ++b) {
        const int cb = xcols[static_cast<std::size_t>(b)];
        if (cb <= ca) wxx(ca, cb) += da * g.dx(r, cb);  // columns are ascending: the lower part
      }
    }
  }
}

}  // namespace zimp::controller::structured
