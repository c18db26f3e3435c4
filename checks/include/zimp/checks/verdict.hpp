#pragma once
// What `zimp check` concludes about one session: the metrics and every invariant with its value,
// threshold and pass/fail. The JSON shape is stable API (checks/README.md).

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace zimp::checks {

struct Invariant {
  std::string name;
  double value = 0.0;
  double threshold = 0.0;
  bool upper_bound = true;  // pass when value <= threshold; otherwise when value >= threshold
  bool pass = true;
  std::string unit;
};

// Streaming results of one session (units in the names). Optional fields are absent when the log
// lacks what they need (no plans, no SIM_TRUTH, ...); their invariants are then left out too.
struct Metrics {
  double duration_s = 0.0;
  long state_ticks = 0;         // ALIENGO_STATE messages in the checked window
  long zmp_ticks = 0;           // ticks where the ZMP and margin were computed
  long violation_ticks = 0;     // margin below violation_margin_m (or no foot in contact)
  long no_support_ticks = 0;    // no foot in contact: counted as violations
  double violation_percent = 0.0;
  // The same share over the ticks with three or four feet down only (the paper's controller
  // constrains the ZMP there; two-foot segments cannot satisfy a margin); absent without such ticks.
  long three_four_feet_ticks = 0;
  long three_four_feet_violation_ticks = 0;
  std::optional<double> violation_percent_three_four_feet;
  // Disturbance pulses (SIM_TRUTH's end-effector force above kPulseForce_n for at most
  // kMaxPulse_s) and, for each, the time from its end until roll and pitch are both back under
  // kRecoveredTilt_rad (0 when they never left; NaN: not back by the end or a fall).
  std::vector<double> pulse_end_s;
  std::vector<double> pulse_recovery_s;
  std::optional<double> max_pulse_recovery_s;
  double min_margin_m = 0.0;
  double mean_margin_m = 0.0;
  double two_foot_support_s = 0.0;
  double two_foot_support_percent = 0.0;
  double rms_pitch_deg = 0.0;
  double rms_roll_deg = 0.0;
  std::optional<double> grf_effort_n;
  std::optional<double> peak_grf_effort_n;  // the largest tick's horizontal effort (pull-release: the paper's peak GRF)
  long friction_cone_violations = 0;
  long unilateral_violations = 0;
  long torque_limit_violations = 0;
  long position_limit_violations = 0;
  long state_gaps = 0;
  double max_state_gap_s = 0.0;
  long state_seq_dropped = 0;
  long state_out_of_order = 0;
  std::optional<double> max_state_staleness_s;
  long plans = 0;
  long deadline_misses = 0;
  long solver_failures = 0;
  std::optional<double> deadline_miss_percent;
  std::optional<double> solver_failure_percent;
  std::optional<double> observer_rms_error_n;
  // End-effector tracking (ZIMP_TELEOP's reference against SIM_TRUTH's end-effector, or on
  // hardware the base pose and the arm's encoders through its kinematics), per world axis x, y, z,
  // from kEeSettle_s after the reference started; absent without one.
  std::optional<std::array<double, 3>> eef_rms_error_m, eef_max_error_m;
  std::optional<double> controller_margin_disagreement_m;
  bool fell = false;
  std::optional<double> fall_time_s;  // from the first state
  double min_base_height_m = 0.0;
  double max_tilt_deg = 0.0;
  std::string zmp_source;    // "sim_truth" or "kinematics+imu"
  std::string force_source;  // "sim_truth", "observer" or "none"
};

inline constexpr double kPulseForce_n = 1.0;
inline constexpr double kMaxPulse_s = 0.3;
inline constexpr double kRecoveredTilt_rad = 0.05;
inline constexpr double kEeSettle_s = 2.0;

struct Verdict {
  bool pass = true;
  Metrics metrics;
  std::vector<Invariant> invariants;
  std::vector<std::string> warnings;  // damaged log, undecodable messages, ...
};

nlohmann::json to_json(const Verdict& v);
std::string to_text(const Verdict& v);  // the human table `zimp check` prints

}  // namespace zimp::checks
