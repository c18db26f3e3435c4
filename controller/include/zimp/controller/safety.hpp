#pragma once
// The safety supervisor's input checks: what makes the controller leave control for damping.
// DESIGN.md: a node fed NaN, a non-unit quaternion, stale or out-of-order state goes to a safe
// mode within one tick, says why on ZIMP_EVENT, and never publishes a non-finite command.

#include <cstdint>
#include <optional>
#include <string>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/controller/controller_params.hpp"

namespace zimp::controller {

struct SafeModeCause {
  std::string kind;  // machine-readable ZIMP_EVENT kind: "non_finite_state", "stale_state", ...
  std::string text;  // what exactly, for a human
};

// The previous accepted ALIENGO_STATE, for the staleness and ordering checks.
struct LastState {
  bool valid = false;
  int64_t utime = 0;
  int64_t seq = 0;
};

// Checks one ALIENGO_STATE: finite fields, unit quaternion, seq increasing, utime increasing
// with a gap no longer than safety.stale_after_s. nullopt when it is fit to control with.
std::optional<SafeModeCause> check_state(const SafetyParams& safety, const LastState& last, const aliengo_state_t& s);

// A fall by the robot's fall limits (core/fall.hpp): the base below fall.min_base_height above the
// ground estimate, or its z axis tilted beyond fall.max_tilt_rad from vertical.
std::optional<SafeModeCause> check_fall(const FallLimits& fall, double base_height_above_ground, double tilt_rad);

bool command_is_finite(const aliengo_command_t& c);

// Joint damping only (kp = 0, tau_ff = 0): the robot sinks slowly instead of falling hard.
// q_des is the measured q where finite (kp is zero, so it has no effect; it is never non-finite).
void fill_damping_command(const SafetyParams& safety, const aliengo_state_t& s, aliengo_command_t& c);

}  // namespace zimp::controller
