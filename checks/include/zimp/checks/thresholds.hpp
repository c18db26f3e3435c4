#pragma once
// Thresholds of the invariants, from the `checks:` section of a scenario file. Every field has a
// documented default (checks/README.md) so a scenario names only what it changes. A fall is not
// a threshold here: it is the robot config's (robot.fall, core/fall.hpp), the plant's and the
// controller's too.

#include <string>

namespace zimp::checks {

struct Thresholds {
  double window_start_s = 1.0;            // ignore the first second (the plant settling on its feet)
  double violation_margin_m = 0.04;       // a state tick with margin below this is a violation (paper)
  double max_violation_percent = 10.0;
  double min_margin_m = -0.05;            // the minimum margin must stay above this
  double max_rms_pitch_deg = 5.0;
  double max_rms_roll_deg = 5.0;
  double max_grf_effort_n = 100.0;
  double friction_mu = 0.6;               // friction coefficient the commanded forces must respect
  int max_friction_cone_violations = 0;   // per commanded (plan node 0) stance-foot force
  int max_unilateral_violations = 0;
  int max_torque_limit_violations = 0;    // state ticks with |tau_est| above the robot's limit
  int max_position_limit_violations = 0;  // state ticks with a joint outside its range
  double max_state_gap_s = 0.01;          // longer intervals between states count as gaps
  int max_state_gaps = 0;
  double max_state_staleness_s = 0.01;    // age of the state a command was computed from
  double mpc_deadline_s = 0.02;           // a plan that took longer (or says LATE/SKIPPED) missed it
  double max_deadline_miss_percent = 1.0;
  double max_solver_failure_percent = 1.0;
  double max_observer_rms_error_n = 5.0;  // |ZIMP_WRENCH force - SIM_TRUTH ee_force|, RMS
  double max_controller_disagreement_m = 0.05;  // mean |plan margin[0] - recomputed margin|
};

// Reads the optional `checks:` mapping of a scenario (YAML text); unknown keys are errors
// naming the field, so a typo never silently keeps a default. Missing section: all defaults.
Thresholds parse_thresholds(const std::string& scenario_yaml, const std::string& source);

}  // namespace zimp::checks
