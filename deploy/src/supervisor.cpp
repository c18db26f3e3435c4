#include "zimp/deploy/supervisor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "zimp/channels.hpp"
#include "finite.hpp"
#include "zimp/core/config.hpp"
#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/support_polygon.hpp"

namespace zimp::deploy {
namespace {

// What a frozen link repeats: the joints and the IMU (a robot's encoders and IMU are never
// bit-identical over many ticks while it is powered).
void sensors_of(const aliengo_state_t& m, double* out) {
  std::memcpy(out, m.q, sizeof m.q);
  std::memcpy(out + 12, m.dq, sizeof m.dq);
  std::memcpy(out + 24, m.imu_gyro, sizeof m.imu_gyro);
  std::memcpy(out + 27, m.imu_accel, sizeof m.imu_accel);
  std::memcpy(out + 30, m.imu_orientation, sizeof m.imu_orientation);
}

// A state fit to supervise with: finite joints and IMU, a unit IMU quaternion.
std::optional<std::string> state_problem(const aliengo_state_t& m) {
  if (!all_finite(m.q, 12) || !all_finite(m.dq, 12) || !all_finite(m.imu_orientation, 4) || !all_finite(m.imu_gyro, 3) ||
      !all_finite(m.imu_accel, 3)) {
    return std::string("a non-finite joint or IMU field");
  }
  const double* o = m.imu_orientation;
  const double norm = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
  if (std::abs(norm - 1.0) > 1e-3) return "IMU quaternion norm " + std::to_string(norm);
  return std::nullopt;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f s", s);
  return b;
}

double clamp_counted(double v, double lo, double hi, int& clamped) {
  const double c = std::clamp(v, lo, hi);
  if (c != v) ++clamped;
  return c;
}

void enter(SupervisorState& s, SupervisorMode m, int64_t now_us, SupervisorOutput& out) {
  s.mode = m;
  s.mode_since_us = now_us;
  out.events.push_back({"mode", std::string("supervisor mode ") + to_string(m), 0.0});
}

void fault(SupervisorState& s, const std::string& kind, const std::string& text, double value, int64_t now_us,
           SupervisorOutput& out) {
  s.fault = kind;
  out.events.push_back({"fault", kind + ": " + text, value});
  enter(s, SupervisorMode::Damping, now_us, out);
}

input_ref_t ref(const char* channel, int64_t seq, int64_t utime) {
  input_ref_t r;
  r.channel = channel;
  r.seq = seq;
  r.utime = utime;
  return r;
}

// The first fault of this tick's inputs, checked in this order (the e-stop first: the operator
// said so), or nullopt.
struct Fault {
  std::string kind, text;
  double value;
};
std::optional<Fault> find_fault(const SupervisorParams& p, const SupervisorState& s, const SupervisorInput& in) {
  const double us = 1e-6;
  if (in.estop) return Fault{"estop", "e-stop asked", 0.0};
  if (s.last_tick_us) {
    const double gap = static_cast<double>(in.now_us - *s.last_tick_us) * us;
    if (gap > p.max_tick_gap_s) {
      return Fault{"loop_stall", "this tick came " + seconds(gap) + " after the last (limit " + seconds(p.max_tick_gap_s) + ")", gap};
    }
  }
  if (in.state != nullptr) {
    const double age = static_cast<double>(in.now_us - in.state_received_us) * us;
    if (age > p.state_timeout_s) {
      return Fault{"stale_state", "last ALIENGO_STATE " + seconds(age) + " old (limit " + seconds(p.state_timeout_s) + ")", age};
    }
    if (auto problem = state_problem(*in.state)) return Fault{"bad_state", *problem, 0.0};
    if (s.identical_states >= p.frozen_state_ticks) {
      return Fault{"frozen_state", std::to_string(s.identical_states) + " states in a row with the same joints and IMU",
                   static_cast<double>(s.identical_states)};
    }
    const double tilt = imu_tilt_rad(*in.state);
    if (tilt > p.max_tilt_rad) {
      return Fault{"tilt", "base tilted " + std::to_string(tilt) + " rad (limit " + std::to_string(p.max_tilt_rad) + ")", tilt};
    }
    if (s.zmp_outside_since_us) {
      const int64_t outside_us = in.now_us - *s.zmp_outside_since_us;
      const double outside = static_cast<double>(outside_us) * us;
      if (outside_us >= std::llround(p.zmp_outside_s * 1e6)) {  // in whole us: 100 ticks of 2 ms are 0.2 s
        return Fault{"zmp_margin",
                     "the ZMP (from the IMU) " + std::to_string(-s.zmp_margin) + " m outside the support polygon for " +
                         seconds(outside) + " (limit " + std::to_string(p.max_zmp_outside_m) + " m for " + seconds(p.zmp_outside_s) + ")",
                     s.zmp_margin};
      }
    }
  }
  if (in.command == nullptr) {
    if (s.mode == SupervisorMode::Active) return Fault{"no_command", "the command was withdrawn", 0.0};
    if (s.first_state_us) {
      const double waited = static_cast<double>(in.now_us - *s.first_state_us) * us;
      if (waited > p.startup_timeout_s) {
        return Fault{"no_command", "no ALIENGO_COMMAND " + seconds(waited) + " after the first state", waited};
      }
    }
    return std::nullopt;
  }
  if (!command_finite(*in.command)) {
    return Fault{"non_finite_command", "ALIENGO_COMMAND seq " + std::to_string(in.command->seq) + " has a non-finite field", 0.0};
  }
  const double age = static_cast<double>(in.now_us - in.command_received_us) * us;
  if (age > p.command_timeout_s) {
    return Fault{"stale_command", "last ALIENGO_COMMAND " + seconds(age) + " old (limit " + seconds(p.command_timeout_s) + ")", age};
  }
  if (in.state != nullptr) {  // the command's utime is the robot state's it answers (robot clock)
    const double behind = static_cast<double>(in.state->utime - in.command->utime) * us;
    if (behind > p.max_command_lag_s) {
      return Fault{"stale_command",
                   "last ALIENGO_COMMAND answers a state " + seconds(behind) + " older than the latest (limit " +
                       seconds(p.max_command_lag_s) + ")",
                   behind};
    }
  }
  return std::nullopt;
}

// The controller's command within the limits, its gains and feed-forward ramped by `ramp` (0..1).
void pass_clamped(const SupervisorParams& p, const SupervisorState& s, const aliengo_command_t& c, double ramp,
                  aliengo_command_t& out, int& clamped) {
  const RobotParams& r = p.robot;
  out.mode = c.mode;
  for (int j = 0; j < 12; ++j) {
    const int k = j % 3;
    const double limit = r.torque_limit[k];
    out.q_des[j] = clamp_counted(c.q_des[j], r.joint_lower[k] + p.joint_limit_margin_rad,
                                 r.joint_upper[k] - p.joint_limit_margin_rad, clamped);
    out.dq_des[j] = clamp_counted(c.dq_des[j], -r.velocity_limit[k], r.velocity_limit[k], clamped);
    const double kp = clamp_counted(c.kp[j], 0.0, p.max_kp, clamped);
    const double kd = clamp_counted(c.kd[j], 0.0, p.max_kd, clamped);
    double tau_ff = clamp_counted(c.tau_ff[j], -limit, limit, clamped);
    out.kp[j] = ramp * kp;
    out.kd[j] = p.damping_kd[k] + ramp * (kd - p.damping_kd[k]);  // from Damping's kd to the command's
    tau_ff *= ramp;
    // The torque this makes at the measured joint: beyond the motor's limit, less feed-forward.
    const double tau = out.kp[j] * (out.q_des[j] - s.hold_q[j]) + out.kd[j] * out.dq_des[j] + tau_ff;
    if (std::abs(tau) > limit) {
      tau_ff = std::clamp(tau_ff - (tau - std::copysign(limit, tau)), -limit, limit);
      ++clamped;
    }
    out.tau_ff[j] = tau_ff;
  }
}

// The measured joint inside its range: a target beyond the range is refused by the motor driver
// (and by zimp-sim) even with kp = 0, and a collapsing leg can pass its limit.
double in_range(const RobotParams& r, int j, double q) { return std::clamp(q, r.joint_lower[j % 3], r.joint_upper[j % 3]); }

void fill_damping(const SupervisorParams& p, const SupervisorState& s, aliengo_command_t& out) {
  for (int j = 0; j < 12; ++j) {
    out.q_des[j] = in_range(p.robot, j, s.hold_q[j]);
    out.dq_des[j] = 0.0;
    out.kp[j] = 0.0;
    out.kd[j] = p.damping_kd[j % 3];
    out.tau_ff[j] = 0.0;
  }
}

void fill_lie_down(const SupervisorParams& p, const SupervisorState& s, double alpha, aliengo_command_t& out) {
  const double a = alpha * alpha * (3.0 - 2.0 * alpha);  // smoothstep: starts and ends at rest
  for (int j = 0; j < 12; ++j) {
    const int k = j % 3;
    const double from = in_range(p.robot, j, s.lie_down_from[j]);
    out.q_des[j] = from + a * (p.lie_down_joints[k] - from);
    out.dq_des[j] = 0.0;
    out.kp[j] = p.lie_down_kp[k];
    out.kd[j] = p.lie_down_kd[k];
    out.tau_ff[j] = 0.0;
  }
}

}  // namespace

SupervisorParams parse_supervisor_config(const std::string& yaml_text, const std::string& source, const RobotParams& robot) {
  const ConfigReader root(yaml_text, source);
  const ConfigReader c = root.child("supervisor");
  SupervisorParams p;
  p.robot = robot;
  p.startup_timeout_s = c.positive("startup_timeout_s");
  p.command_timeout_s = c.positive("command_timeout_s");
  p.max_command_lag_s = c.positive("max_command_lag_s");
  p.state_timeout_s = c.positive("state_timeout_s");
  p.max_tick_gap_s = c.positive("max_tick_gap_s");
  const double frozen = c.positive("frozen_state_ticks");
  if (frozen != std::floor(frozen) || frozen > 1e6) c.fail("frozen_state_ticks", "must be a whole number of ticks");
  p.frozen_state_ticks = static_cast<int>(frozen);
  p.max_tilt_rad = c.positive("max_tilt_rad");
  p.max_zmp_outside_m = c.non_negative("max_zmp_outside_m");
  p.zmp_outside_s = c.positive("zmp_outside_s");
  p.joint_limit_margin_rad = c.non_negative("joint_limit_margin_rad");
  p.max_kp = c.positive("max_kp");
  p.max_kd = c.positive("max_kd");
  p.soft_start_s = c.positive("soft_start_s");
  p.damping_kd = c.positive_vec3("damping_kd");
  p.damping_s = c.non_negative("damping_s");
  p.lie_down_joints = c.vec3("lie_down_joints");
  p.lie_down_s = c.positive("lie_down_s");
  p.lie_down_kp = c.positive_vec3("lie_down_kp");
  p.lie_down_kd = c.positive_vec3("lie_down_kd");
  for (int k = 0; k < 3; ++k) {
    if (p.lie_down_joints[k] < robot.joint_lower[k] || p.lie_down_joints[k] > robot.joint_upper[k]) {
      c.fail("lie_down_joints", "joint " + std::to_string(k) + " outside the robot's joint range");
    }
    if (2 * p.joint_limit_margin_rad >= robot.joint_upper[k] - robot.joint_lower[k]) {
      c.fail("joint_limit_margin_rad", "leaves no range for joint " + std::to_string(k));
    }
  }
  root.reject_unknown_keys();
  return p;
}

const char* to_string(SupervisorMode m) {
  switch (m) {
    case SupervisorMode::Waiting: return "waiting";
    case SupervisorMode::Active: return "active";
    case SupervisorMode::Damping: return "damping";
    case SupervisorMode::LyingDown: return "lying_down";
    case SupervisorMode::Down: return "down";
  }
  return "?";
}

int8_t command_mode(SupervisorMode m) {
  switch (m) {
    case SupervisorMode::Waiting:
    case SupervisorMode::Damping: return aliengo_command_t::MODE_DAMPING;
    case SupervisorMode::LyingDown:
    case SupervisorMode::Down: return aliengo_command_t::MODE_STOP;
    case SupervisorMode::Active: return aliengo_command_t::MODE_WALK;
  }
  return aliengo_command_t::MODE_DAMPING;
}

bool command_finite(const aliengo_command_t& c) {
  return all_finite(c.q_des, 12) && all_finite(c.dq_des, 12) && all_finite(c.kp, 12) && all_finite(c.kd, 12) &&
         all_finite(c.tau_ff, 12);
}

double imu_tilt_rad(const aliengo_state_t& state) {
  const double* o = state.imu_orientation;
  if (!all_finite(o, 4)) return std::nan("");
  const Quat q(o[0], o[1], o[2], o[3]);
  const Vec3 z = q.normalized().toRotationMatrix().col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

std::optional<double> imu_zmp_margin(const RobotParams& robot, const aliengo_state_t& state) {
  if (!all_finite(state.imu_orientation, 4) || !all_finite(state.imu_accel, 3) || !all_finite(state.q, 12)) return std::nullopt;
  const Quat o(state.imu_orientation[0], state.imu_orientation[1], state.imu_orientation[2], state.imu_orientation[3]);
  const Mat3 level = o.normalized().toRotationMatrix();
  const Vec3 f = level * Vec3(state.imu_accel[0], state.imu_accel[1], state.imu_accel[2]);
  if (!(f.z() > 0.5 * kGravity)) return std::nullopt;
  std::array<Vec3, kNumLegs> feet{};
  std::array<bool, kNumLegs> contact{};
  int down = 0;
  double ground = 0.0;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    feet[leg] = level * leg_foot_position(robot, static_cast<Leg>(i), Vec3(state.q[3 * i], state.q[3 * i + 1], state.q[3 * i + 2]));
    contact[leg] = state.foot_contact[i];
    if (contact[leg]) {
      ++down;
      ground += feet[leg].z();
    }
  }
  if (down < 3) return std::nullopt;
  const double height = -ground / down;  // the base origin above the stance feet
  const Vec2 zmp = -height * f.head<2>() / f.z();
  return support_polygon_margin(support_polygon(feet, contact), zmp);
}

SupervisorOutput supervisor_step(const SupervisorParams& p, SupervisorState& s, const SupervisorInput& in) {
  SupervisorOutput out;
  // The state: a new one (by seq) is compared with the last for freezing, and its joints held.
  if (in.state != nullptr && (!s.have_state || in.state->seq != s.last_state_seq)) {
    double sensors[34];
    sensors_of(*in.state, sensors);
    s.identical_states = s.have_state && std::memcmp(sensors, s.last_sensors, sizeof sensors) == 0 ? s.identical_states + 1 : 0;
    std::memcpy(s.last_sensors, sensors, sizeof sensors);
    s.have_state = true;
    s.last_state_seq = in.state->seq;
    if (!s.first_state_us) s.first_state_us = in.now_us;
    if (all_finite(in.state->q, 12)) std::memcpy(s.hold_q, in.state->q, sizeof s.hold_q);
    const std::optional<double> margin = imu_zmp_margin(p.robot, *in.state);
    if (margin && *margin < -p.max_zmp_outside_m) {
      s.zmp_margin = *margin;
      if (!s.zmp_outside_since_us) s.zmp_outside_since_us = in.now_us;
    } else {
      s.zmp_outside_since_us.reset();
    }
  }

  const bool latched = s.mode != SupervisorMode::Waiting && s.mode != SupervisorMode::Active;
  if (!latched) {
    const std::optional<Fault> found = find_fault(p, s, in);
    s.last_tick_us = in.now_us;
    if (const auto& f = found) {
      fault(s, f->kind, f->text, f->value, in.now_us, out);
    } else if (s.mode == SupervisorMode::Waiting && in.command != nullptr) {
      enter(s, SupervisorMode::Active, in.now_us, out);
    }
  }
  const double in_mode = static_cast<double>(in.now_us - s.mode_since_us) * 1e-6;
  if (s.mode == SupervisorMode::Damping && in_mode >= p.damping_s) {
    std::memcpy(s.lie_down_from, s.hold_q, sizeof s.lie_down_from);
    enter(s, SupervisorMode::LyingDown, in.now_us, out);
  } else if (s.mode == SupervisorMode::LyingDown && in_mode >= p.lie_down_s) {
    enter(s, SupervisorMode::Down, in.now_us, out);
  }

  aliengo_command_t& c = out.command;
  c.utime = in.state != nullptr ? in.state->utime : in.now_us;  // answers the robot's latest state
  c.seq = 0;  // the link numbers what it sends
  c.mode = command_mode(s.mode);
  c.n_inputs = 0;
  c.inputs.clear();
  if (in.state != nullptr) c.inputs.push_back(ref(channel::kAliengoState, in.state->seq, in.state->utime));
  const double since = static_cast<double>(in.now_us - s.mode_since_us) * 1e-6;
  switch (s.mode) {
    case SupervisorMode::Active:
      pass_clamped(p, s, *in.command, std::clamp(since / p.soft_start_s, 0.0, 1.0), c, out.clamped);
      c.inputs.push_back(ref(channel::kAliengoCommand, in.command->seq, in.command->utime));
      ++s.commands_passed;
      break;
    case SupervisorMode::LyingDown: fill_lie_down(p, s, std::clamp(since / p.lie_down_s, 0.0, 1.0), c); break;
    case SupervisorMode::Down: fill_lie_down(p, s, 1.0, c); break;
    case SupervisorMode::Waiting:
    case SupervisorMode::Damping: fill_damping(p, s, c); break;
  }
  c.n_inputs = static_cast<int32_t>(c.inputs.size());
  s.values_clamped += out.clamped;
  out.mode = s.mode;
  return out;
}

}  // namespace zimp::deploy
