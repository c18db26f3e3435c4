#include "zimp/controller/observer.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "zimp/channels.hpp"
#include "zimp/controller/messages.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/core/config.hpp"

namespace zimp::controller {
namespace {

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// Why an input pair cannot be used, or nullptr.
const char* refusal(const ObserverParams& p, const ObserverState& s, const aliengo_state_t& base, const arm_state_t* arm) {
  if (arm == nullptr) return "no ARM_STATE yet";
  if (!finite(arm->q, 3) || !finite(arm->dq, 3)) return "non-finite ARM_STATE";
  if (!finite(base.base_orientation, 4) || !finite(base.base_position, 3) || !finite(base.imu_accel, 3) ||
      !finite(base.imu_gyro, 3)) {
    return "non-finite ALIENGO_STATE";
  }
  const double norm = std::hypot(std::hypot(base.base_orientation[0], base.base_orientation[1]),
                                 std::hypot(base.base_orientation[2], base.base_orientation[3]));
  if (std::abs(norm - 1.0) > 1e-3) return "ALIENGO_STATE orientation is not a unit quaternion";
  if (s.running && base.utime <= s.last_utime) return "ALIENGO_STATE utime not after the last one";
  if (1e-6 * static_cast<double>(base.utime - arm->utime) > p.stale_after_s || arm->utime > base.utime) {
    return "ARM_STATE not of this tick";
  }
  return nullptr;
}

Vec3 field_at_mount(const ObserverParams& p, const aliengo_state_t& base) {
  return arm_field_at_mount(Vec3(base.imu_accel[0], base.imu_accel[1], base.imu_accel[2]),
                            Vec3(base.imu_gyro[0], base.imu_gyro[1], base.imu_gyro[2]), p.arm.mount);
}

}  // namespace

ObserverConfigFiles parse_observer_config_files(const std::string& yaml_text, const std::string& source) {
  const ConfigReader root(yaml_text, source);
  return {root.child("observer").text("arm_config")};
}

ObserverParams parse_observer_config(const std::string& yaml_text, const std::string& source, const ArmParams& arm,
                                     double payload_kg, const std::string& regime) {
  const ConfigReader root(yaml_text, source);
  const ConfigReader o = root.child("observer");
  o.allow("arm_config");
  ObserverParams p;
  p.arm = arm;
  p.payload_kg = payload_kg >= 0 ? payload_kg : o.non_negative("payload");
  if (payload_kg >= 0) o.allow("payload");
  const ArmRegime r = regime.empty() ? parse_regime(o.text("regime"), source, o.path("regime"))
                                     : parse_regime(regime, "command line", "--regime");
  if (!regime.empty()) o.allow("regime");
  try {
    p.springs = make_arm_setup(arm, p.payload_kg, r).springs;
  } catch (const std::invalid_argument& e) {
    o.fail("payload", e.what());
  }
  p.gain = o.positive("gain");
  p.jacobian_damping = o.non_negative("jacobian_damping");
  p.stale_after_s = o.positive("stale_after_s");
  root.reject_unknown_keys();
  return p;
}

ObserverOutputs observer_step(const ObserverParams& p, ObserverState& s, const ObserverInputs& in) {
  ObserverOutputs out;
  if (in.base == nullptr) return out;
  const aliengo_state_t& base = *in.base;
  if (const char* why = refusal(p, s, base, in.arm)) {
    // Started again from the next good pair: an integral over a gap or a bad sample is wrong.
    if (s.running) {
      // Names the arm state it refused too, so that a replay is fed that one (replay/README.md).
      std::vector<input_ref_t> refs{state_ref(base)};
      if (in.arm != nullptr) refs.push_back(ref(channel::kArmState, in.arm->seq, in.arm->utime));
      event_t e = make_event(s.event_seq++, base.utime, "observer_reset", why, refs);
      e.source = kObserverNodeName;
      out.events.push_back(std::move(e));
    }
    s.running = false;
    return out;
  }
  const arm_state_t& arm = *in.arm;
  const Vec3 q(arm.q[0], arm.q[1], arm.q[2]);
  const Vec3 dq(arm.dq[0], arm.dq[1], arm.dq[2]);
  const Vec3 momentum = arm_mass_matrix(p.arm, p.payload_kg, q) * dq;
  const Vec3 torque = arm_spring_damper_torque(p.springs, q, dq) +
                      arm_gravity_torque(p.arm, p.payload_kg, q, field_at_mount(p, base)) +
                      arm_momentum_velocity_term(p.arm, p.payload_kg, q, dq);
  if (!s.running) {
    s.running = true;
    s.initial_momentum = momentum;
    s.integral.setZero();
    s.residual.setZero();
  } else {
    const double dt = 1e-6 * static_cast<double>(base.utime - s.last_utime);
    s.integral += (s.last_torque + s.residual) * dt;
    s.residual = p.gain * (momentum - s.initial_momentum - s.integral);
  }
  s.last_torque = torque;
  s.last_utime = base.utime;

  // tau_ext = J' F: F = (J J' + lambda^2 I)^-1 J r, J^-T r where the arm is far from singular.
  const Mat3 j = arm_ee_jacobian(p.arm, q);
  const Mat3 jjt = j * j.transpose() + p.jacobian_damping * p.jacobian_damping * Mat3::Identity();
  const Vec3 force_base = jjt.ldlt().solve(j * s.residual);
  const Quat orientation(base.base_orientation[0], base.base_orientation[1], base.base_orientation[2],
                         base.base_orientation[3]);
  const Mat3 rotation = orientation.normalized().toRotationMatrix();
  const Vec3 force = rotation * force_base;
  const Vec3 point = Vec3(base.base_position[0], base.base_position[1], base.base_position[2]) +
                     rotation * arm_forward_kinematics(p.arm, q).end_effector;

  wrench_t w{};
  w.utime = base.utime;
  w.seq = s.wrench_seq++;
  for (int i = 0; i < 3; ++i) {
    w.force[i] = force[i];
    w.torque[i] = 0.0;  // a point force at the end-effector
    w.point[i] = point[i];
    w.residual[i] = s.residual[i];
  }
  set_inputs(w, {state_ref(base), ref(channel::kArmState, arm.seq, arm.utime)});
  out.wrench = w;
  return out;
}

event_t ObserverNode::refused(const std::string& channel, std::size_t size) {
  // Stamped with the last state's time: the node's only clock is its inputs.
  event_t e = make_event(state_.event_seq++, state_.last_utime, "message_refused",
                         channel + ": " + std::to_string(size) + " bytes that are not one intact message of its type", {},
                         static_cast<double>(size));
  e.source = kObserverNodeName;
  return e;
}

}  // namespace zimp::controller
