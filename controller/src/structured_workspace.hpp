#pragma once
// Internal to the structured solver (structured_solver.hpp): one stage's data, iterate,
// residuals, Riccati factors and Newton direction, in buffers of compile-time maximum size.
//
// Stage k = 0..N-1 owns u_k (its free inputs, the slack last), x_{k+1} and the multiplier of its
// dynamics. Its one-sided inequalities are the box bounds of the free inputs (masked where a
// bound is absent) and the general rows  Dx x_k + Du u_k - d >= 0  (hard rows, each finite side
// once; soft rows with the slack's column 1). At k = 0 the state part of a row is folded into d.
//
// The Newton step, after the inequality slacks t and multipliers lam are eliminated
// (Sigma = lam / t), is the KKT system of an equality-constrained LQ problem:
//   Rt_k du_k + St_k dx_k + B_k' dpi_k          = -rho_u_k
//   Qt_k dx_k + St_k' du_k + A_k' dpi_k - dpi_{k-1} = -rho_x_k      (dx_0 = 0)
//   A_k dx_k + B_k du_k + r_pi_k                = dx_{k+1}
// solved by the Riccati recursion dpi_{k-1} = P_k dx_k + p_k, backward, then forward. Each stage
// factors one block matrix (HPIPM's way, in the classical rather than square-root form):
//   W = [ Rt + B'PB   .          ]   lower triangle; its Cholesky on the first m columns gives
//       [ St' + A'PB  Qt + A'PA  ]   L_uu (of G), L_xu = L' L_uu^-T, and in the trailing block
// the Schur complement Qt + A'PA - L' G^-1 L = P_k.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "zimp/controller/structured_solver.hpp"

namespace zimp::controller::structured {

inline constexpr int kMaxX = kStructuredMaxStates;
inline constexpr int kMaxU = kStructuredMaxInputs + 1;  // with the slack
inline constexpr int kMaxG = kStructuredMaxRows;

template <int MaxRows, int MaxCols>
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxRows, MaxCols>;
template <int MaxRows>
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

using MatXX = Mat<kMaxX, kMaxX>;
using MatXU = Mat<kMaxX, kMaxU>;
using MatUX = Mat<kMaxU, kMaxX>;
using MatUU = Mat<kMaxU, kMaxU>;
using MatGX = Mat<kMaxG, kMaxX>;
using MatGU = Mat<kMaxG, kMaxU>;
using MatWW = Mat<kMaxU + kMaxX, kMaxU + kMaxX>;
using VecX = Vec<kMaxX>;
using VecU = Vec<kMaxU>;
using VecG = Vec<kMaxG>;

// Inequality variables of one block (box lower, box upper or general rows).
template <int MaxRows>
struct Inequalities {
  Vec<MaxRows> t, lam;        // slack t >= 0 and its multiplier lam >= 0
  Vec<MaxRows> r;             // primal residual: (constraint value) - t
  Vec<MaxRows> dt, dlam;      // Newton direction
  Vec<MaxRows> dt_aff, dlam_aff;
  Vec<MaxRows> rc;            // complementarity right-hand side
  Vec<MaxRows> w;             // (rc + lam r) / t: what the inequalities add to the LQ gradient
  Vec<MaxRows> sigma;         // lam / t
  Vec<MaxRows> inv_t;         // mask / t (factor_newton)
  Vec<MaxRows> mask;          // 1: the inequality exists (box bounds only; rows are all real)
  void resize(int n) {
    for (Vec<MaxRows>* v : {&t, &lam, &r, &dt, &dlam, &dt_aff, &dlam_aff, &rc, &w, &sigma, &inv_t, &mask}) v->resize(n);
  }
};

// A = I + E with E mostly zero (the SRBD's A = I + A_c dt: E has 8 of 144 entries), kept as E's
// entries: the products with A then cost E's entries, not nx^3. Any other A is used dense.
struct IdentityPlusSparse {
  bool used = false;
  // No index is both a row and a column of E's entries (the SRBD's: positions and angles read,
  // velocities written): M E and E' M can then be added into M itself.
  bool in_place = false;
  int count = 0;
  std::array<int, kMaxX * kMaxX> row{}, col{};
  std::array<double, kMaxX * kMaxX> value{};
};

// Which columns of each general row are non-zero (in Du a friction row has 2 of 13, a ZMP row 3
// to 5; the SRBD's rows have no state part): the rows' products cost their non-zeros.
template <int MaxCols>
struct RowPattern {
  std::array<int, kMaxG> count{};
  std::array<std::array<int, MaxCols>, kMaxG> column{};
};

// The non-zero rows of each column of B (an SRBD force column has 8 of 12).
struct ColumnPattern {
  std::array<int, kMaxU> count{};
  std::array<std::array<int, kMaxX>, kMaxU> row{};
};

struct Stage {
  // ---- data (load_problem) ----
  int m = 0;                              // free inputs, the slack last (its column of B is zero)
  std::array<int, kMaxU> input_of{};      // free input -> problem input index (nu = the slack)
  MatXX a;
  IdentityPlusSparse a_sparse;
  MatXU b;
  ColumnPattern b_pattern;
  VecX c;                                 // with the fixed inputs' contribution
  VecX hx, gx;                            // cost on x_{k+1}: 0.5 x' diag(hx) x + gx' x
  bool has_hxx = false;                   // an output cost: 0.5 x' hxx x more (hxx = 2 Y' W Y, full)
  MatXX hxx;
  VecU hu, gu;                            // cost on u_k
  VecU lo, hi;                            // box bounds (where the masks say they exist)
  int ng = 0;                             // general one-sided rows
  MatGX dx;
  MatGU du;
  VecG d;
  RowPattern<kMaxU> du_pattern;
  RowPattern<kMaxX> dx_pattern;
  bool rows_on_state = false;             // some row has a non-zero state part (never at k = 0)

  // ---- iterate ----
  VecU u;
  VecX x;                                 // x_{k+1}
  VecX pi;                                // multiplier of this stage's dynamics
  Inequalities<kMaxU> box_lo, box_hi;
  Inequalities<kMaxG> rows;

  // ---- residuals ----
  VecU r_u;                               // stationarity in u_k
  VecX r_x;                               // stationarity in x_{k+1}
  VecX r_pi;                              // dynamics: A x_k + B u_k + c - x_{k+1}

  // ---- Newton system ----
  VecU rho_u;
  VecX rho_x;
  MatXX p_mat;                            // P_{k+1}, the cost-to-go Hessian of x_{k+1}
  VecX p_vec;                             // p_{k+1}
  MatXU pb;                               // P_{k+1} B_k
  MatXX pa;                               // P_{k+1} A_k
  MatWW factor;                           // W above, factored: L_uu top left, L_xu below it
  VecU inv_pivot;                         // 1 / diagonal of L_uu
  VecU y;                                 // L_uu^{-1} h_k
  VecX tmp_x;
  VecU tmp_u;

  VecU u_acceptable;                      // the last iterate that met the acceptable tolerance
  VecX x_acceptable;

  // ---- direction ----
  VecU du_dir, du_aff;
  VecX dx_dir, dx_aff, dpi_dir, dpi_aff;
};

struct Workspace {
  std::vector<Stage> stages;  // grows only; a stage's buffers never move once allocated
  int horizon = 0, nx = 0, nu = 0;
  int inequalities = 0;       // existing one-sided inequalities over the horizon
  VecX x0;
  double data_scale = 1.0;    // the largest gradient, right-hand side or bound: residuals are relative to it
  bool dynamics_residual_present = true;  // some |r_pi| above rounding (compute_residuals)
  bool have_acceptable = false;           // the stages' *_acceptable hold an iterate
};

}  // namespace zimp::controller::structured

namespace zimp::controller {
struct StructuredWorkspace : structured::Workspace {};
}  // namespace zimp::controller
