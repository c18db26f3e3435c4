#include "zimp/controller/plan_message.hpp"

namespace zimp::controller {

int8_t plan_status(SolveStatus s) {
  switch (s) {
    case SolveStatus::Ok: return plan_t::STATUS_OK;
    case SolveStatus::MaxIterations: return plan_t::STATUS_MAX_ITER;
    case SolveStatus::Infeasible: return plan_t::STATUS_INFEASIBLE;
    case SolveStatus::Failed: return plan_t::STATUS_FAILED;
  }
  return plan_t::STATUS_FAILED;
}

plan_t make_plan_message(const MpcParams& mpc, const std::string& solver, const SrbdState& x0,
                         const std::vector<SrbdStage>& stages, const SolveResult& result, int64_t utime, int64_t seq) {
  plan_t m;
  m.utime = utime;
  m.seq = seq;
  m.solver_status = plan_status(result.status);
  m.solver = solver;
  m.iterations = result.iterations;
  m.solve_time_s = 0.0;
  m.dt = mpc.dt;
  const bool have = result.solution.u.size() == stages.size() && result.solution.x.size() == stages.size();
  m.n_nodes = have ? static_cast<int32_t>(stages.size()) : 0;
  for (int k = 0; k < m.n_nodes; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const Eigen::VectorXd& u = result.solution.u[kk];
    const Eigen::VectorXd x = k == 0 ? x0.vector() : result.solution.x[kk - 1];
    std::vector<double> grf(12), base(12), arm(6, 0.0), zmp(2);
    for (int i = 0; i < 12; ++i) {
      grf[static_cast<std::size_t>(i)] = u[i];
      base[static_cast<std::size_t>(i)] = x[i];
    }
    for (int i = 0; i < 6 && 12 + i < x.size(); ++i) arm[static_cast<std::size_t>(i)] = x[12 + i];  // the ARMPC's
    const Vec2 p = center_of_pressure(u, stages[kk].contact, stages[kk].feet);
    const double margin = zmp_margin(p, stages[kk].contact, stages[kk].feet);
    // NaN never goes on the wire: an unloaded node reports ZMP and margin 0.
    zmp[0] = std::isfinite(p.x()) ? p.x() : 0.0;
    zmp[1] = std::isfinite(p.y()) ? p.y() : 0.0;
    m.grf.push_back(grf);
    m.base_state.push_back(base);
    m.arm_state.push_back(arm);
    m.zmp.push_back(zmp);
    m.margin.push_back(std::isfinite(margin) ? margin : 0.0);
    m.slack.push_back(result.solution.slack[kk]);
    std::vector<int8_t> contact(4);
    for (int i = 0; i < 4; ++i) contact[static_cast<std::size_t>(i)] = stages[kk].contact[static_cast<std::size_t>(i)];
    m.contact.push_back(contact);
  }
  m.n_inputs = 0;
  return m;
}

}  // namespace zimp::controller
