#include "zimp/checks/verdict.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace zimp::checks {
namespace {

// JSON has no NaN or infinity: such values are null ("not measured").
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json number(const std::optional<double>& v) { return v ? number(*v) : nlohmann::json(nullptr); }
nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}
nlohmann::json axes(const std::optional<std::array<double, 3>>& v) {
  return v ? numbers(std::vector<double>(v->begin(), v->end())) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json to_json(const Verdict& v) {
  const Metrics& m = v.metrics;
  nlohmann::json metrics = {
      {"duration_s", number(m.duration_s)},
      {"state_ticks", m.state_ticks},
      {"zmp_ticks", m.zmp_ticks},
      {"violation_ticks", m.violation_ticks},
      {"no_support_ticks", m.no_support_ticks},
      {"violation_percent", number(m.violation_percent)},
      {"three_four_feet_ticks", m.three_four_feet_ticks},
      {"violation_percent_three_four_feet", number(m.violation_percent_three_four_feet)},
      {"pulse_end_s", numbers(m.pulse_end_s)},
      {"pulse_recovery_s", numbers(m.pulse_recovery_s)},
      {"max_pulse_recovery_s", number(m.max_pulse_recovery_s)},
      {"min_margin_m", number(m.min_margin_m)},
      {"mean_margin_m", number(m.mean_margin_m)},
      {"two_foot_support_s", number(m.two_foot_support_s)},
      {"two_foot_support_percent", number(m.two_foot_support_percent)},
      {"rms_pitch_deg", number(m.rms_pitch_deg)},
      {"rms_roll_deg", number(m.rms_roll_deg)},
      {"grf_effort_n", number(m.grf_effort_n)},
      {"peak_grf_effort_n", number(m.peak_grf_effort_n)},
      {"friction_cone_violations", m.friction_cone_violations},
      {"unilateral_violations", m.unilateral_violations},
      {"torque_limit_violations", m.torque_limit_violations},
      {"position_limit_violations", m.position_limit_violations},
      {"state_gaps", m.state_gaps},
      {"max_state_gap_s", number(m.max_state_gap_s)},
      {"state_seq_dropped", m.state_seq_dropped},
      {"state_out_of_order", m.state_out_of_order},
      {"max_state_staleness_s", number(m.max_state_staleness_s)},
      {"plans", m.plans},
      {"deadline_misses", m.deadline_misses},
      {"deadline_miss_percent", number(m.deadline_miss_percent)},
      {"solver_failures", m.solver_failures},
      {"solver_failure_percent", number(m.solver_failure_percent)},
      {"observer_rms_error_n", number(m.observer_rms_error_n)},
      {"eef_rms_error_m", axes(m.eef_rms_error_m)},
      {"eef_max_error_m", axes(m.eef_max_error_m)},
      {"controller_margin_disagreement_m", number(m.controller_margin_disagreement_m)},
      {"fell", m.fell},
      {"fall_time_s", number(m.fall_time_s)},
      {"min_base_height_m", number(m.min_base_height_m)},
      {"max_tilt_deg", number(m.max_tilt_deg)},
      {"zmp_source", m.zmp_source},
      {"force_source", m.force_source},
  };
  nlohmann::json invariants = nlohmann::json::array();
  for (const Invariant& i : v.invariants) {
    invariants.push_back({{"name", i.name},
                          {"value", number(i.value)},
                          {"threshold", number(i.threshold)},
                          {"bound", i.upper_bound ? "max" : "min"},
                          {"unit", i.unit},
                          {"pass", i.pass}});
  }
  return {{"pass", v.pass}, {"metrics", metrics}, {"invariants", invariants}, {"warnings", v.warnings}};
}

std::string to_text(const Verdict& v) {
  std::ostringstream out;
  out << std::setprecision(4);
  for (const std::string& w : v.warnings) out << "warning: " << w << "\n";
  out << std::left << std::setw(34) << "invariant" << std::setw(14) << "value" << std::setw(16) << "threshold" << "result\n";
  for (const Invariant& i : v.invariants) {
    std::ostringstream bound;
    bound << std::setprecision(4) << (i.upper_bound ? "<= " : ">= ") << i.threshold;
    out << std::left << std::setw(34) << i.name << std::setw(14) << i.value << std::setw(16) << bound.str()
        << (i.pass ? "pass" : "FAIL") << "\n";
  }
  const Metrics& m = v.metrics;
  out << "ZMP from " << m.zmp_source << ", f_ext from " << m.force_source << "; " << m.state_ticks << " state ticks over "
      << m.duration_s << " s, mean margin " << m.mean_margin_m << " m, two-foot support " << m.two_foot_support_percent
      << " % of ticks\n";
  out << "violations " << m.violation_percent << " % of all ticks, "
      << (m.violation_percent_three_four_feet ? std::to_string(*m.violation_percent_three_four_feet) + " %" : std::string("-"))
      << " of the " << m.three_four_feet_ticks << " three- and four-foot ticks\n";
  if (!m.pulse_end_s.empty()) {
    out << m.pulse_end_s.size() << " disturbance pulses, recovery (roll and pitch under 0.05 rad) after each:";
    for (double r : m.pulse_recovery_s) out << " " << (std::isnan(r) ? std::string("never") : std::to_string(r) + " s");
    out << "\n";
  }
  if (m.eef_rms_error_m && m.eef_max_error_m) {
    const auto& r = *m.eef_rms_error_m;
    const auto& x = *m.eef_max_error_m;
    out << "end-effector tracking from " << kEeSettle_s << " s after its reference started, x / y / z: RMS " << r[0] << " / "
        << r[1] << " / " << r[2] << " m, max " << x[0] << " / " << x[1] << " / " << x[2] << " m\n";
  }
  out << (v.pass ? "PASS" : "FAIL") << "\n";
  return out.str();
}

}  // namespace zimp::checks
