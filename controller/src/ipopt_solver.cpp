#include "zimp/controller/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <dlfcn.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <vector>

namespace zimp::controller {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kNoBound = 2e19;  // Ipopt's default nlp_*_bound_inf is 1e19

struct Triplet {
  Index row, col;
  Number value;
};

// The OCP as an Ipopt TNLP. Variables per stage k: [u_k | x_{k+1} | s_k], so the KKT matrix is
// banded. Rows per stage: dynamics (nx), hard rows, soft rows. The constant Jacobian is built once.
class OcpNlp final : public Ipopt::TNLP {
 public:
  OcpNlp(const MpcProblem& prob, const WarmStart& warm) : prob_(prob), warm_(warm) {
    nx_ = prob.nx();
    nu_ = prob.nu();
    stride_ = nu_ + nx_ + 1;
    Index row = 0;
    for (int k = 0; k < prob.horizon(); ++k) {
      const MpcStage& s = prob.stages[static_cast<std::size_t>(k)];
      const Eigen::VectorXd ax0 = k == 0 ? Eigen::VectorXd(s.a * prob.x0) : Eigen::VectorXd::Zero(nx_);
      // Dynamics: x_{k+1} - A x_k - B u_k = c (+ A x0 at k = 0).
      for (int i = 0; i < nx_; ++i) {
        jac_.push_back({row + i, x_col(k + 1) + i, 1.0});
        add_dense(row + i, s.b.row(i), u_col(k), -1.0);
        if (k > 0) add_dense(row + i, s.a.row(i), x_col(k), -1.0);
        g_lower_.push_back(s.c[i] + ax0[i]);
        g_upper_.push_back(s.c[i] + ax0[i]);
      }
      row += nx_;
      add_rows(row, k, s.hard, false);
      add_rows(row, k, s.soft, true);
      // The output cost's Hessian 2 Y' W Y: its diagonal joins the cost's, its lower off-diagonal
      // non-zeros are entries of their own.
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(nx_, nx_);
      if (s.outputs() > 0) h = 2.0 * s.y_map.transpose() * s.y_weight.asDiagonal() * s.y_map;
      output_diagonal_.push_back(h.diagonal());
      for (int i = 0; i < nx_; ++i) {
        for (int j = 0; j < i; ++j) {
          if (h(i, j) != 0.0) output_entries_.push_back({x_col(k + 1) + i, x_col(k + 1) + j, h(i, j)});
        }
      }
    }
    m_ = row;
  }

  MpcTrajectory solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  double objective = 0.0;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = stride_ * prob_.horizon();
    m = m_;
    nnz_jac = static_cast<Index>(jac_.size());
    nnz_h = n + static_cast<Index>(output_entries_.size());  // the diagonal, then the output costs' couplings
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (int k = 0; k < prob_.horizon(); ++k) {
      const MpcStage& s = prob_.stages[static_cast<std::size_t>(k)];
      for (int i = 0; i < nu_; ++i) {
        xl[u_col(k) + i] = s.u_lower[i];
        xu[u_col(k) + i] = s.u_upper[i];
      }
      for (int i = 0; i < nx_; ++i) {
        xl[x_col(k + 1) + i] = -kNoBound;
        xu[x_col(k + 1) + i] = kNoBound;
      }
      xl[s_col(k)] = 0.0;
      xu[s_col(k)] = kNoBound;
    }
    for (Index r = 0; r < m; ++r) {
      gl[r] = g_lower_[static_cast<std::size_t>(r)];
      gu[r] = g_upper_[static_cast<std::size_t>(r)];
    }
    return true;
  }

  bool get_starting_point(Index, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    const MpcTrajectory& g = warm_.guess;
    const bool use_guess = static_cast<int>(g.u.size()) == prob_.horizon() && static_cast<int>(g.x.size()) == prob_.horizon();
    for (int k = 0; k < prob_.horizon(); ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const MpcStage& s = prob_.stages[kk];
      for (int i = 0; i < nu_; ++i) {
        const double u = use_guess && g.u[kk].size() == nu_ ? g.u[kk][i] : s.u_ref[i];
        z[u_col(k) + i] = std::clamp(u, s.u_lower[i], s.u_upper[i]);
      }
      for (int i = 0; i < nx_; ++i) z[x_col(k + 1) + i] = use_guess && g.x[kk].size() == nx_ ? g.x[kk][i] : prob_.x0[i];
      z[s_col(k)] = use_guess ? std::max(0.0, g.slack[kk]) : 0.0;
    }
    return true;
  }

  bool eval_f(Index, const Number* z, bool, Number& f) override {
    f = 0;
    for (int k = 0; k < prob_.horizon(); ++k) {
      const MpcStage& s = prob_.stages[static_cast<std::size_t>(k)];
      for (int i = 0; i < nx_; ++i) f += s.q_diag[i] * sq(z[x_col(k + 1) + i] - s.x_ref[i]);
      if (s.outputs() > 0) f += output_error(s, z, k).cwiseAbs2().dot(s.y_weight);
      for (int i = 0; i < nu_; ++i) f += s.r_diag[i] * sq(z[u_col(k) + i] - s.u_ref[i]);
      const double sl = z[s_col(k)];
      f += s.slack_linear * sl + s.slack_quadratic * sl * sl;
    }
    return true;
  }

  bool eval_grad_f(Index, const Number* z, bool, Number* grad) override {
    for (int k = 0; k < prob_.horizon(); ++k) {
      const MpcStage& s = prob_.stages[static_cast<std::size_t>(k)];
      for (int i = 0; i < nx_; ++i) grad[x_col(k + 1) + i] = 2 * s.q_diag[i] * (z[x_col(k + 1) + i] - s.x_ref[i]);
      if (s.outputs() > 0) {
        const Eigen::VectorXd g = 2.0 * s.y_map.transpose() * s.y_weight.cwiseProduct(output_error(s, z, k));
        for (int i = 0; i < nx_; ++i) grad[x_col(k + 1) + i] += g[i];
      }
      for (int i = 0; i < nu_; ++i) grad[u_col(k) + i] = 2 * s.r_diag[i] * (z[u_col(k) + i] - s.u_ref[i]);
      grad[s_col(k)] = s.slack_linear + 2 * s.slack_quadratic * z[s_col(k)];
    }
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index m, Number* g) override {
    for (Index r = 0; r < m; ++r) g[r] = 0;
    for (const Triplet& t : jac_) g[t.row] += t.value * z[t.col];
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    for (std::size_t i = 0; i < jac_.size(); ++i) {
      if (values == nullptr) {
        rows[i] = jac_[i].row;
        cols[i] = jac_[i].col;
      } else {
        values[i] = jac_[i].value;
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (values == nullptr) {
      for (Index i = 0; i < n; ++i) rows[i] = cols[i] = i;
      for (std::size_t e = 0; e < output_entries_.size(); ++e) {
        rows[n + static_cast<Index>(e)] = output_entries_[e].row;
        cols[n + static_cast<Index>(e)] = output_entries_[e].col;
      }
      return true;
    }
    for (int k = 0; k < prob_.horizon(); ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const MpcStage& s = prob_.stages[kk];
      for (int i = 0; i < nx_; ++i) values[x_col(k + 1) + i] = obj_factor * (2 * s.q_diag[i] + output_diagonal_[kk][i]);
      for (int i = 0; i < nu_; ++i) values[u_col(k) + i] = obj_factor * 2 * s.r_diag[i];
      values[s_col(k)] = obj_factor * 2 * s.slack_quadratic;
    }
    for (std::size_t e = 0; e < output_entries_.size(); ++e) values[n + static_cast<Index>(e)] = obj_factor * output_entries_[e].value;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index, const Number* z, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    objective = obj;
    solution = {};
    for (int k = 0; k < prob_.horizon(); ++k) {
      solution.x.push_back(Eigen::Map<const Eigen::VectorXd>(z + x_col(k + 1), nx_));
      solution.u.push_back(Eigen::Map<const Eigen::VectorXd>(z + u_col(k), nu_));
      solution.slack.push_back(z[s_col(k)]);
    }
  }

 private:
  static double sq(double v) { return v * v; }
  Eigen::VectorXd output_error(const MpcStage& s, const Number* z, int k) const {
    return s.y_map * Eigen::Map<const Eigen::VectorXd>(z + x_col(k + 1), nx_) - s.y_ref;
  }
  Index u_col(int k) const { return k * stride_; }
  Index x_col(int k) const { return (k - 1) * stride_ + nu_; }  // x_k, k >= 1
  Index s_col(int k) const { return k * stride_ + nu_ + nx_; }

  void add_dense(Index row, const Eigen::MatrixXd::ConstRowXpr& coeffs, Index col0, double sign) {
    for (Eigen::Index j = 0; j < coeffs.size(); ++j) {
      if (coeffs[j] != 0.0) jac_.push_back({row, col0 + static_cast<Index>(j), sign * coeffs[j]});
    }
  }

  void add_rows(Index& row, int k, const LinearRows& rows, bool soft) {
    for (int r = 0; r < rows.rows(); ++r) {
      add_dense(row, rows.cu.row(r), u_col(k), 1.0);
      double shift = 0.0;  // at k = 0 the state term is known: move it to the bounds
      if (k > 0) {
        add_dense(row, rows.cx.row(r), x_col(k), 1.0);
      } else {
        shift = rows.cx.row(r).dot(prob_.x0);
      }
      if (soft) jac_.push_back({row, s_col(k), 1.0});
      g_lower_.push_back(rows.lower[r] - shift);
      g_upper_.push_back(soft ? kNoBound : rows.upper[r] - shift);
      ++row;
    }
  }

  const MpcProblem& prob_;
  const WarmStart& warm_;
  std::vector<Eigen::VectorXd> output_diagonal_;  // per stage: the diagonal of 2 Y' W Y
  std::vector<Triplet> output_entries_;           // its lower off-diagonal non-zeros, all stages
  int nx_ = 0, nu_ = 0;
  Index stride_ = 0, m_ = 0;
  std::vector<Triplet> jac_;
  std::vector<Number> g_lower_, g_upper_;
};

SolveStatus status_from(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return SolveStatus::Ok;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveStatus::MaxIterations;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::Infeasible;
    default: return SolveStatus::Failed;
  }
}

}  // namespace

void force_single_threaded_blas() {
  for (const char* variable : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS"}) {
    setenv(variable, "1", 1);  // for BLAS libraries loaded later and for child processes
  }
  using SetThreads = void (*)(int);
  for (const char* symbol : {"openblas_set_num_threads", "bli_thread_set_num_threads", "MKL_Set_Num_Threads"}) {
    if (void* f = dlsym(RTLD_DEFAULT, symbol)) reinterpret_cast<SetThreads>(f)(1);
  }
}

IpoptMpcSolver::IpoptMpcSolver(IpoptOptions options) : options_(options) { force_single_threaded_blas(); }

SolveResult IpoptMpcSolver::solve(const MpcProblem& problem, const WarmStart& warm) const {
  SolveResult out;
  if (const std::string bad = validate_problem(problem); !bad.empty()) {
    out.message = "invalid problem: " + bad;
    return out;
  }
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    auto opt = app->Options();
    opt->SetIntegerValue("print_level", options_.print_level);
    opt->SetStringValue("sb", "yes");
    opt->SetStringValue("linear_solver", "mumps");
    opt->SetStringValue("hessian_constant", "yes");
    opt->SetStringValue("jac_c_constant", "yes");
    opt->SetStringValue("jac_d_constant", "yes");
    opt->SetStringValue("mehrotra_algorithm", "yes");
    opt->SetIntegerValue("max_iter", options_.max_iterations);
    opt->SetNumericValue("tol", options_.tolerance);
    if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
      out.message = "Ipopt initialisation failed";
      return out;
    }
    Ipopt::SmartPtr<OcpNlp> nlp = new OcpNlp(problem, warm);
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    out.status = status_from(st);
    out.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    out.objective = nlp->objective;
    out.solution = nlp->solution;
    if (out.status != SolveStatus::Ok) out.message = "Ipopt status " + std::to_string(static_cast<int>(st));
    for (const auto& u : out.solution.u) {
      if (!u.allFinite()) {
        out.status = SolveStatus::Failed;
        out.message = "non-finite solution";
      }
    }
  } catch (const std::exception& e) {
    out = {};
    out.message = std::string("Ipopt threw: ") + e.what();
  } catch (...) {
    out = {};
    out.message = "Ipopt threw";
  }
  return out;
}

}  // namespace zimp::controller
