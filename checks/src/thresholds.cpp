#include "zimp/checks/thresholds.hpp"

#include <cmath>
#include <functional>
#include <map>

#include "zimp/core/config.hpp"

namespace zimp::checks {

Thresholds parse_thresholds(const std::string& scenario_yaml, const std::string& source) {
  Thresholds t;
  const ConfigReader root(scenario_yaml, source);
  // Top-level `checks:` beside sim/'s `scenario:` mapping, or inside it.
  const bool nested = root.has("scenario") && root.child("scenario").has("checks");
  if (!root.has("checks") && !nested) return t;
  const ConfigReader c = nested ? root.child("scenario").child("checks") : root.child("checks");
  using Reader = std::function<void(const ConfigReader&, const std::string&)>;
  auto real = [](double& field) -> Reader { return [&field](const ConfigReader& r, const std::string& k) { field = r.number(k); }; };
  auto non_neg = [](double& field) -> Reader {
    return [&field](const ConfigReader& r, const std::string& k) { field = r.non_negative(k); };
  };
  auto count = [](int& field) -> Reader {
    return [&field](const ConfigReader& r, const std::string& k) {
      const double v = r.non_negative(k);
      if (v != std::floor(v)) r.fail(k, "must be a whole number");
      field = static_cast<int>(v);
    };
  };
  const std::map<std::string, Reader> fields = {
      {"window_start_s", non_neg(t.window_start_s)},
      {"violation_margin_m", real(t.violation_margin_m)},
      {"max_violation_percent", non_neg(t.max_violation_percent)},
      {"min_margin_m", real(t.min_margin_m)},
      {"max_rms_pitch_deg", non_neg(t.max_rms_pitch_deg)},
      {"max_rms_roll_deg", non_neg(t.max_rms_roll_deg)},
      {"max_grf_effort_n", non_neg(t.max_grf_effort_n)},
      {"friction_mu", non_neg(t.friction_mu)},
      {"max_friction_cone_violations", count(t.max_friction_cone_violations)},
      {"max_unilateral_violations", count(t.max_unilateral_violations)},
      {"max_torque_limit_violations", count(t.max_torque_limit_violations)},
      {"max_position_limit_violations", count(t.max_position_limit_violations)},
      {"max_state_gap_s", non_neg(t.max_state_gap_s)},
      {"max_state_gaps", count(t.max_state_gaps)},
      {"max_state_staleness_s", non_neg(t.max_state_staleness_s)},
      {"mpc_deadline_s", non_neg(t.mpc_deadline_s)},
      {"max_deadline_miss_percent", non_neg(t.max_deadline_miss_percent)},
      {"max_solver_failure_percent", non_neg(t.max_solver_failure_percent)},
      {"max_observer_rms_error_n", non_neg(t.max_observer_rms_error_n)},
      {"max_controller_disagreement_m", non_neg(t.max_controller_disagreement_m)},
  };
  for (const auto& [key, read] : fields) {
    if (c.has(key)) read(c, key);
  }
  c.reject_unknown_keys();  // "checks.max_violaton_percent: unknown key, did you mean max_violation_percent?"
  return t;
}

}  // namespace zimp::checks
