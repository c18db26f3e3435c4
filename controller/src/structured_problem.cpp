// The structured solver's view of an MpcProblem (structured_workspace.hpp): fixed inputs
// eliminated, the slack appended as the last free input, hard rows split into their finite
// sides, soft rows given the slack's column, x_0 folded into stage 0. And the starting point.

#include "structured_internal.hpp"
#include "structured_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zimp::controller::structured {
namespace {

constexpr double kNoBound = 1e19;  // as Ipopt: a bound at or beyond this is none

bool finite_bound(double b) { return std::abs(b) < kNoBound; }

}  // namespace

LoadResult load_problem(const MpcProblem& prob, Workspace& w) {
  const int nx = prob.nx(), nu = prob.nu(), n = prob.horizon();
  if (nx > kMaxX || nu > kMaxU - 1) return {SolveStatus::Failed, "problem larger than the solver's compile-time sizes"};
  if (static_cast<int>(w.stages.size()) < n) w.stages.resize(static_cast<std::size_t>(n));
  w.horizon = n;
  w.nx = nx;
  w.nu = nu;
  w.x0 = prob.x0;
  w.inequalities = 0;
  double scale = 1.0;
  const auto grow_scale = [&scale](double v) {
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  };

  for (int k = 0; k < n; ++k) {
    const MpcStage& s = prob.stages[static_cast<std::size_t>(k)];
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    // Free inputs; a fixed one (equal bounds) moves into c, its rows' bounds and a constant cost.
    VecU fixed;
    fixed.setZero(nu);
    g.m = 0;
    for (int j = 0; j < nu; ++j) {
      if (s.u_lower[j] > s.u_upper[j]) return {SolveStatus::Infeasible, "an input's lower bound is above its upper bound"};
      if (s.u_lower[j] == s.u_upper[j]) {
        fixed[j] = s.u_lower[j];
      } else {
        g.input_of[static_cast<std::size_t>(g.m++)] = j;
      }
    }
    g.input_of[static_cast<std::size_t>(g.m++)] = nu;  // the slack
    const int m = g.m;

    g.a = s.a;
    g.b.resize(nx, m);
    g.c = s.c;
    for (int j = 0; j < nu; ++j) {
      if (fixed[j] != 0.0) g.c += s.b.col(j) * fixed[j];
    }
    g.hx = 2.0 * s.q_diag;
    g.gx = -2.0 * s.q_diag.cwiseProduct(s.x_ref);
    // The output cost (Y x - yr)' W (Y x - yr): Hessian 2 Y' W Y, gradient -2 Y' W yr. In loops:
    // the problem's matrices are heap-sized, the workspace's are not.
    g.has_hxx = s.outputs() > 0;
    if (g.has_hxx) {
      g.hxx.setZero(nx, nx);
      for (int r = 0; r < s.outputs(); ++r) {
        const double wr = 2.0 * s.y_weight[r];
        for (int j = 0; j < nx; ++j) {
          const double yj = wr * s.y_map(r, j);
          if (yj == 0.0) continue;
          g.gx[j] -= yj * s.y_ref[r];
          for (int i = 0; i < nx; ++i) g.hxx(i, j) += yj * s.y_map(r, i);
        }
      }
    }
    g.hu.resize(m);
    g.gu.resize(m);
    g.lo.resize(m);
    g.hi.resize(m);
    g.box_lo.resize(m);
    g.box_hi.resize(m);
    for (int jj = 0; jj < m; ++jj) {
      const int j = g.input_of[static_cast<std::size_t>(jj)];
      const bool slack = j == nu;
      if (slack) {
        g.b.col(jj).setZero();
      } else {
        g.b.col(jj) = s.b.col(j);
      }
      g.hu[jj] = slack ? 2.0 * s.slack_quadratic : 2.0 * s.r_diag[j];
      g.gu[jj] = slack ? s.slack_linear : -2.0 * s.r_diag[j] * s.u_ref[j];
      g.lo[jj] = slack ? 0.0 : s.u_lower[j];
      g.hi[jj] = slack ? kNoBound : s.u_upper[j];
      g.box_lo.mask[jj] = finite_bound(g.lo[jj]) ? 1.0 : 0.0;
      g.box_hi.mask[jj] = finite_bound(g.hi[jj]) ? 1.0 : 0.0;
      if (g.box_lo.mask[jj] == 0.0) g.lo[jj] = 0.0;
      if (g.box_hi.mask[jj] == 0.0) g.hi[jj] = 0.0;
      w.inequalities += static_cast<int>(g.box_lo.mask[jj] + g.box_hi.mask[jj]);
      grow_scale(g.gu[jj]);
      grow_scale(g.lo[jj]);
      grow_scale(g.hi[jj]);
    }
    for (int i = 0; i < nx; ++i) {
      grow_scale(g.gx[i]);
      grow_scale(g.c[i]);
    }

    // General rows, one-sided: sign (cx x + cu u) >= sign bound, i.e. Dx x + Du u - d >= 0.
    g.ng = 0;
    g.dx.resize(kMaxG, nx);
    g.du.resize(kMaxG, m);
    g.d.resize(kMaxG);
    g.rows_on_state = false;
    bool overflow = false;
    const auto add_row = [&](const Eigen::MatrixXd& cx, const Eigen::MatrixXd& cu, int r, double sign, double bound,
                             bool soft) -> const char* {
      double rhs = sign * bound - sign * cu.row(r).dot(fixed.head(nu));
      Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxX> row_x = sign * cx.row(r);
      if (k == 0) {
        rhs -= row_x.dot(prob.x0);
        row_x.setZero();
      }
      bool any = soft || row_x.cwiseAbs().maxCoeff() > 0.0;
      for (int jj = 0; jj + 1 < m; ++jj) any = any || cu(r, g.input_of[static_cast<std::size_t>(jj)]) != 0.0;
      if (!any) {  // a constant row: it holds or the problem is infeasible
        return rhs > 1e-9 * std::max(1.0, std::abs(bound)) ? "a hard row without free variables cannot hold" : nullptr;
      }
      if (g.ng >= kMaxG) {
        overflow = true;
        return nullptr;
      }
      g.dx.row(g.ng) = row_x;
      for (int jj = 0; jj < m; ++jj) {
        const int j = g.input_of[static_cast<std::size_t>(jj)];
        g.du(g.ng, jj) = j == nu ? (soft ? 1.0 : 0.0) : sign * cu(r, j);
      }
      g.d[g.ng] = rhs;
      g.rows_on_state = g.rows_on_state || row_x.cwiseAbs().maxCoeff() > 0.0;
      grow_scale(rhs);
      ++g.ng;
      return nullptr;
    };
    for (int r = 0; r < s.hard.rows(); ++r) {
      const char* bad = nullptr;
      if (finite_bound(s.hard.lower[r])) bad = add_row(s.hard.cx, s.hard.cu, r, 1.0, s.hard.lower[r], false);
      if (bad == nullptr && finite_bound(s.hard.upper[r])) bad = add_row(s.hard.cx, s.hard.cu, r, -1.0, s.hard.upper[r], false);
      if (bad != nullptr) return {SolveStatus::Infeasible, bad};
    }
    for (int r = 0; r < s.soft.rows(); ++r) {
      if (finite_bound(s.soft.lower[r])) add_row(s.soft.cx, s.soft.cu, r, 1.0, s.soft.lower[r], true);
    }
    if (overflow) return {SolveStatus::Failed, "more rows in a stage than the solver's compile-time sizes"};
    g.dx.conservativeResize(g.ng, nx);
    g.du.conservativeResize(g.ng, m);
    g.d.conservativeResize(g.ng);
    g.rows.resize(g.ng);
    g.rows.mask.setOnes();
    find_sparsity(g, nx);
    w.inequalities += g.ng;
  }
  w.data_scale = scale;
  return {SolveStatus::Ok, nullptr};
}

namespace {

// Inputs strictly inside their box, by a share of its width or of the bound's size.
double inside_box(const Stage& g, int jj, double u) {
  const double lo = g.lo[jj], hi = g.hi[jj];
  const bool has_lo = g.box_lo.mask[jj] != 0.0, has_hi = g.box_hi.mask[jj] != 0.0;
  const double width = has_lo && has_hi ? hi - lo : std::numeric_limits<double>::infinity();
  const double inset = std::min(0.25 * width, 1e-2 * std::max(1.0, std::max(std::abs(lo), std::abs(hi))));
  if (has_lo) u = std::max(u, lo + inset);
  if (has_hi) u = std::min(u, hi - inset);
  return u;
}

// The states from x_0 through the dynamics, so that the first Newton step starts on them.
void roll_out(Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const VecX& x_prev = k == 0 ? w.x0 : w.stages[static_cast<std::size_t>(k - 1)].x;
    a_times(g, x_prev, g.x);
    g.x.noalias() += g.b * g.u;
    g.x += g.c;
  }
}

// Without a warm start: the optimum of the LQ problem without its inequalities (one Newton step
// with every multiplier zero), then put inside the boxes. From the references instead (zero
// forces for the SRBD) the first steps were cut to a few percent and a cold ARMPC solve took
// 18 iterations.
void unconstrained_guess(Workspace& w) {
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    for (auto* q : {&g.box_lo, &g.box_hi}) {
      q->t.setOnes();
      q->lam.setZero();
      q->rc.setZero();
    }
    g.rows.t.setOnes();
    g.rows.lam.setZero();
    g.rows.rc.setZero();
  }
  compute_residuals(w);
  if (!factor_newton(w)) return;  // keep the references
  solve_newton(w, false);
  for (int k = 0; k < w.horizon; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    for (int jj = 0; jj < g.m; ++jj) {
      const double u = g.u[jj] + g.du_dir[jj];
      if (std::isfinite(u)) g.u[jj] = inside_box(g, jj, u);
    }
  }
  roll_out(w);
}

}  // namespace

void reference_point(const MpcProblem& prob, const WarmStart* warm, Workspace& w) {
  const int n = w.horizon, nx = w.nx, nu = w.nu;
  const bool use_guess = warm != nullptr && static_cast<int>(warm->guess.u.size()) == n &&
                         static_cast<int>(warm->guess.slack.size()) == n;
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const MpcStage& s = prob.stages[kk];
    Stage& g = w.stages[kk];
    g.u.resize(g.m);
    for (int jj = 0; jj < g.m; ++jj) {
      const int j = g.input_of[static_cast<std::size_t>(jj)];
      double u = j == nu ? 0.0 : s.u_ref[j];
      if (use_guess) {
        const MpcTrajectory& guess = warm->guess;
        u = j == nu ? guess.slack[kk] : (guess.u[kk].size() == nu ? guess.u[kk][j] : u);
      }
      if (!std::isfinite(u)) u = 0.0;
      g.u[jj] = inside_box(g, jj, u);
    }
    g.pi.setZero(nx);
  }
  roll_out(w);
}

void initial_point(const MpcProblem& prob, const WarmStart* warm, Workspace& w) {
  const int n = w.horizon;
  reference_point(prob, warm, w);
  const bool have_guess = warm != nullptr && static_cast<int>(warm->guess.u.size()) == n;
  if (!have_guess) unconstrained_guess(w);
  // Inequality slacks at the constraint values, kept away from zero; multipliers so that every
  // complementarity product starts at the same value: a centred start. Both relative to the
  // data's scale (tuned on the problems of walking sessions: 8.6 iterations on average at
  // 1e-5 and 1e-2 of it, against 11.6 with slacks and multipliers of 1).
  const double slack_floor = 1e-5 * (1.0 + w.data_scale), initial_gap = 1e-2 * (1.0 + w.data_scale);
  for (int k = 0; k < n; ++k) {
    Stage& g = w.stages[static_cast<std::size_t>(k)];
    const VecX& x_prev = k == 0 ? w.x0 : w.stages[static_cast<std::size_t>(k - 1)].x;
    const auto start = [&](auto& ineq, int rows, auto value_of) {
      for (int i = 0; i < rows; ++i) {
        if (ineq.mask[i] == 0.0) {
          ineq.t[i] = 1.0;
          ineq.lam[i] = 0.0;
          continue;
        }
        // A violated inequality starts with its slack at the violation's size, not at the
        // floor: with a multiplier of initial_gap / floor it would dominate the first steps
        // (duty-0.7 problems: 10.6 iterations on average, 9.8 this way).
        ineq.t[i] = std::max(std::abs(value_of(i)), slack_floor);
        ineq.lam[i] = initial_gap / ineq.t[i];
      }
    };
    start(g.box_lo, g.m, [&](int i) { return g.u[i] - g.lo[i]; });
    start(g.box_hi, g.m, [&](int i) { return g.hi[i] - g.u[i]; });
    start(g.rows, g.ng, [&](int i) { return g.dx.row(i).dot(x_prev) + g.du.row(i).dot(g.u) - g.d[i]; });
  }
}

}  // namespace zimp::controller::structured
