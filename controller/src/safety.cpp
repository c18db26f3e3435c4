#include "zimp/controller/safety.hpp"

#include <cmath>

#include "zimp/controller/leg_command.hpp"
#include "zimp/core/fall.hpp"

namespace zimp::controller {
namespace {

template <std::size_t N>
bool all_finite(const double (&v)[N]) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

std::optional<SafeModeCause> first_non_finite(const aliengo_state_t& s) {
  const std::pair<const char*, bool> fields[] = {
      {"base_position", all_finite(s.base_position)},
      {"base_orientation", all_finite(s.base_orientation)},
      {"base_linear_velocity", all_finite(s.base_linear_velocity)},
      {"base_angular_velocity", all_finite(s.base_angular_velocity)},
      {"q", all_finite(s.q)},
      {"dq", all_finite(s.dq)},
  };
  for (const auto& [name, ok] : fields) {
    if (!ok) return SafeModeCause{"non_finite_state", std::string("ALIENGO_STATE.") + name + " is not finite"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<SafeModeCause> check_state(const SafetyParams& safety, const LastState& last, const aliengo_state_t& s) {
  if (auto bad = first_non_finite(s)) return bad;
  const auto& o = s.base_orientation;
  const double norm = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
  if (std::abs(norm - 1.0) > safety.quaternion_tolerance) {
    return SafeModeCause{"bad_quaternion", "ALIENGO_STATE.base_orientation has norm " + std::to_string(norm)};
  }
  if (!last.valid) return std::nullopt;
  if (s.seq <= last.seq || s.utime <= last.utime) {
    return SafeModeCause{"out_of_order_state", "ALIENGO_STATE seq " + std::to_string(s.seq) + " utime " +
                                                   std::to_string(s.utime) + " after seq " + std::to_string(last.seq) +
                                                   " utime " + std::to_string(last.utime)};
  }
  const double gap = 1e-6 * static_cast<double>(s.utime - last.utime);
  if (gap > safety.stale_after_s) {
    return SafeModeCause{"stale_state", "ALIENGO_STATE gap of " + std::to_string(gap) + " s (limit " +
                                            std::to_string(safety.stale_after_s) + " s)"};
  }
  return std::nullopt;
}

std::optional<SafeModeCause> check_fall(const FallLimits& fall, double base_height_above_ground, double tilt_rad) {
  if (!has_fallen(fall, base_height_above_ground, tilt_rad)) return std::nullopt;
  if (base_height_above_ground < fall.min_base_height) {
    return SafeModeCause{"fall", "base " + std::to_string(base_height_above_ground) + " m above the ground (minimum " +
                                     std::to_string(fall.min_base_height) + ")"};
  }
  return SafeModeCause{"fall", "tilt " + std::to_string(tilt_rad) + " rad from vertical (limit " + std::to_string(fall.max_tilt_rad) + ")"};
}

bool command_is_finite(const aliengo_command_t& c) {
  return all_finite(c.q_des) && all_finite(c.dq_des) && all_finite(c.kp) && all_finite(c.kd) && all_finite(c.tau_ff);
}

void fill_damping_command(const SafetyParams& safety, const aliengo_state_t& s, aliengo_command_t& c) {
  c.mode = aliengo_command_t::MODE_DAMPING;
  for (int l = 0; l < kNumLegs; ++l) {
    LegCommand lc;
    for (int j = 0; j < 3; ++j) lc.q_des[j] = std::isfinite(s.q[3 * l + j]) ? s.q[3 * l + j] : 0.0;
    lc.kd = safety.damping_kd;
    set_leg_command(c, static_cast<Leg>(l), lc);
  }
}

}  // namespace zimp::controller
