#include "zimp/controller/mpc_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zimp::controller {

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::Ok: return "ok";
    case SolveStatus::MaxIterations: return "max_iterations";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::Failed: return "failed";
  }
  return "?";
}

std::string validate_problem(const MpcProblem& prob) {
  const long nx = prob.x0.size();
  if (prob.stages.empty()) return "no stages";
  const long nu = prob.stages.front().b.cols();
  for (std::size_t k = 0; k < prob.stages.size(); ++k) {
    const MpcStage& s = prob.stages[k];
    // The message is built only for a bad stage: this runs before every solve.
    const auto at = [k](const char* why) { return "stage " + std::to_string(k) + ": " + why; };
    if (s.a.rows() != nx || s.a.cols() != nx || s.b.rows() != nx || s.b.cols() != nu || s.c.size() != nx) return at("dynamics size");
    if (s.q_diag.size() != nx || s.x_ref.size() != nx || s.r_diag.size() != nu || s.u_ref.size() != nu) return at("cost size");
    if (s.u_lower.size() != nu || s.u_upper.size() != nu) return at("bound size");
    const long ny = s.y_map.rows();
    if ((ny > 0 && s.y_map.cols() != nx) || s.y_ref.size() != ny || s.y_weight.size() != ny) return at("output cost size");
    if (!s.y_map.allFinite() || !s.y_ref.allFinite() || !s.y_weight.allFinite()) return at("output cost not finite");
    if ((s.y_weight.array() < 0).any()) return at("negative output weight (the problem must be convex)");
    for (const LinearRows* r : {&s.hard, &s.soft}) {
      const long m = r->cu.rows();
      if (r->cu.cols() != nu || r->cx.rows() != m || r->cx.cols() != nx || r->lower.size() != m) return at("row size");
    }
    if (s.hard.upper.size() != s.hard.cu.rows()) return at("row size");
    if (!s.a.allFinite() || !s.b.allFinite() || !s.c.allFinite() || !s.x_ref.allFinite() || !s.u_ref.allFinite() ||
        !s.q_diag.allFinite() || !s.r_diag.allFinite() || !std::isfinite(s.slack_linear) ||
        !std::isfinite(s.slack_quadratic)) {
      return at("not finite");
    }
    for (const LinearRows* r : {&s.hard, &s.soft}) {
      if (!r->cx.allFinite() || !r->cu.allFinite()) return at("row not finite");
      if (r->lower.hasNaN() || (r == &s.hard && r->upper.hasNaN())) return at("row bound is NaN");
    }
    if (s.u_lower.hasNaN() || s.u_upper.hasNaN()) return at("input bound is NaN");
    if ((s.q_diag.array() < 0).any() || (s.r_diag.array() < 0).any() || s.slack_quadratic < 0) {
      return at("negative cost weight (the problem must be convex)");
    }
  }
  if (!prob.x0.allFinite()) return "x0 not finite";
  return "";
}

double mpc_objective(const MpcProblem& prob, const MpcTrajectory& traj) {
  double f = 0.0;
  for (std::size_t k = 0; k < prob.stages.size() && k < traj.u.size() && k < traj.x.size(); ++k) {
    const MpcStage& s = prob.stages[k];
    f += (traj.x[k] - s.x_ref).cwiseAbs2().dot(s.q_diag);
    for (int r = 0; r < s.outputs(); ++r) {  // row by row: no temporary (the solvers call this inside a solve)
      const double e = s.y_map.row(r).dot(traj.x[k]) - s.y_ref[r];
      f += s.y_weight[r] * e * e;
    }
    f += (traj.u[k] - s.u_ref).cwiseAbs2().dot(s.r_diag);
    const double sl = k < traj.slack.size() ? traj.slack[k] : 0.0;
    f += s.slack_linear * sl + s.slack_quadratic * sl * sl;
  }
  return f;
}

double MpcViolation::max() const { return std::max({dynamics, bounds, hard_rows, soft_rows}); }

MpcViolation mpc_violation(const MpcProblem& prob, const MpcTrajectory& traj) {
  MpcViolation v;
  constexpr double kNoBound = 1e19;
  const auto worse = [](double& slot, double amount) { slot = std::max(slot, amount); };
  if (traj.x.size() != prob.stages.size() || traj.u.size() != prob.stages.size()) {
    v.dynamics = std::numeric_limits<double>::infinity();
    return v;
  }
  for (std::size_t k = 0; k < prob.stages.size(); ++k) {
    const MpcStage& s = prob.stages[k];
    const Eigen::VectorXd& x_prev = k == 0 ? prob.x0 : traj.x[k - 1];
    const Eigen::VectorXd& u = traj.u[k];
    worse(v.dynamics, (s.a * x_prev + s.b * u + s.c - traj.x[k]).cwiseAbs().maxCoeff());
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      worse(v.bounds, std::max(s.u_lower[j] - u[j], u[j] - s.u_upper[j]));
    }
    if (s.hard.rows() > 0) {
      const Eigen::VectorXd g = s.hard.cx * x_prev + s.hard.cu * u;
      for (int r = 0; r < s.hard.rows(); ++r) {
        if (s.hard.lower[r] > -kNoBound) worse(v.hard_rows, s.hard.lower[r] - g[r]);
        if (s.hard.upper[r] < kNoBound) worse(v.hard_rows, g[r] - s.hard.upper[r]);
      }
    }
    const double slack = k < traj.slack.size() ? traj.slack[k] : 0.0;
    worse(v.soft_rows, -slack);
    if (s.soft.rows() > 0) {
      const Eigen::VectorXd g = s.soft.cx * x_prev + s.soft.cu * u;
      for (int r = 0; r < s.soft.rows(); ++r) {
        if (s.soft.lower[r] > -kNoBound) worse(v.soft_rows, s.soft.lower[r] - g[r] - slack);
      }
    }
  }
  return v;
}

WarmStart shift_solution(const MpcTrajectory& sol, double elapsed_s, double dt) {
  WarmStart w;
  if (sol.empty() || !(dt > 0) || !std::isfinite(elapsed_s)) return w;
  const int n = static_cast<int>(sol.u.size());
  const double shift = std::max(0.0, elapsed_s) / dt;  // in nodes
  w.guess.x.resize(sol.x.size());
  w.guess.u.resize(sol.u.size());
  w.guess.slack.resize(sol.slack.size());
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    // Inputs: the old node that covers the middle of new node k.
    const int j = std::clamp(static_cast<int>(std::floor(k + 0.5 + shift)), 0, n - 1);
    w.guess.u[kk] = sol.u[static_cast<std::size_t>(j)];
    if (kk < sol.slack.size()) w.guess.slack[kk] = sol.slack[std::min(static_cast<std::size_t>(j), sol.slack.size() - 1)];
    // States: x[k] is the state at (k + 1) dt, so the new one sits at old index k + shift.
    if (kk < sol.x.size()) {
      const double s = std::min(k + shift, static_cast<double>(sol.x.size() - 1));
      const auto i0 = static_cast<std::size_t>(std::floor(s));
      const std::size_t i1 = std::min(i0 + 1, sol.x.size() - 1);
      const double a = s - static_cast<double>(i0);
      w.guess.x[kk] = (1 - a) * sol.x[i0] + a * sol.x[i1];
    }
  }
  return w;
}

}  // namespace zimp::controller
