#include "zimp/controller/mpc_problem.hpp"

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
    const std::string at = "stage " + std::to_string(k) + ": ";
    if (s.a.rows() != nx || s.a.cols() != nx || s.b.rows() != nx || s.b.cols() != nu || s.c.size() != nx) return at + "dynamics size";
    if (s.q_diag.size() != nx || s.x_ref.size() != nx || s.r_diag.size() != nu || s.u_ref.size() != nu) return at + "cost size";
    if (s.u_lower.size() != nu || s.u_upper.size() != nu) return at + "bound size";
    for (const LinearRows* r : {&s.hard, &s.soft}) {
      const long m = r->cu.rows();
      if (r->cu.cols() != nu || r->cx.rows() != m || r->cx.cols() != nx || r->lower.size() != m) return at + "row size";
    }
    if (s.hard.upper.size() != s.hard.cu.rows()) return at + "row size";
    if (!s.a.allFinite() || !s.b.allFinite() || !s.c.allFinite() || !s.x_ref.allFinite()) return at + "not finite";
  }
  if (!prob.x0.allFinite()) return "x0 not finite";
  return "";
}

WarmStart shift_solution(const MpcTrajectory& sol) {
  WarmStart w;
  if (sol.empty()) return w;
  w.guess = sol;
  auto shift = [](auto& v) {
    v.erase(v.begin());
    v.push_back(v.back());
  };
  shift(w.guess.x);
  shift(w.guess.u);
  shift(w.guess.slack);
  return w;
}

}  // namespace zimp::controller
