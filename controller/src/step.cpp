#include "zimp/controller/step.hpp"

#include <algorithm>
#include <cmath>

#include "zimp/channels.hpp"
#include "zimp/controller/leg_command.hpp"
#include "zimp/controller/messages.hpp"
#include "zimp/controller/walk_control.hpp"
#include "zimp/core/fall.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::controller {
namespace {

double seconds(int64_t utime) { return 1e-6 * static_cast<double>(utime); }

// An auxiliary message is used only if it is no older than aux_stale_after_s at this tick.
template <typename T>
const T* fresh(const T* msg, const aliengo_state_t& s, const SafetyParams& safety) {
  if (msg == nullptr) return nullptr;
  return seconds(s.utime - msg->utime) <= safety.aux_stale_after_s ? msg : nullptr;
}

double smoothstep(double x) {
  const double a = std::clamp(x, 0.0, 1.0);
  return a * a * (3 - 2 * a);
}

void fill_stand_command(const ControllerParams& p, const ControllerState& state, const BodyState& body, double t,
                        aliengo_command_t& c) {
  const double a = p.stand.ramp_s > 0 ? smoothstep((t - seconds(state.first_utime)) / p.stand.ramp_s) : 1.0;
  const double weight = (p.mpc.mass + (p.wrench_source == WrenchSource::None ? 0.0 : p.arm_load.mass)) * kGravity;
  const Vec3 foot_force_base = body.rotation.transpose() * Vec3(0, 0, weight / kNumLegs);
  c.mode = aliengo_command_t::MODE_STAND;
  for (int l = 0; l < kNumLegs; ++l) {
    const auto leg = static_cast<Leg>(l);
    LegCommand lc;
    lc.q_des = (1 - a) * leg_joints(state.stand_from, leg) + a * p.robot.standing_joints;
    lc.kp = p.stand.gains.kp;
    lc.kd = p.stand.gains.kd;
    if (p.stand.gravity_feedforward) lc.tau_ff = a * leg_stance_torque(p.robot, leg, leg_joints(body.q, leg), foot_force_base);
    set_leg_command(c, leg, lc);
  }
}

// ZIMP_TELEOP commands (each acted on once, by seq) and the configured autostart.
void handle_requests(const ControllerParams& p, ControllerState& state, const ControllerInputs& in, const BodyState& body,
                     double t, ControllerOutputs& out) {
  const aliengo_state_t& s = *in.state;
  if (in.teleop != nullptr && in.teleop->seq != state.last_teleop_seq) {
    state.last_teleop_seq = in.teleop->seq;
    const teleop_t& tp = *in.teleop;
    const Vec3 v(tp.base_velocity[0], tp.base_velocity[1], tp.base_velocity[2]);
    const EndEffectorTarget ee{Vec3(tp.ee_reference[0], tp.ee_reference[1], tp.ee_reference[2]),
                               Vec3(tp.ee_reference_velocity[0], tp.ee_reference_velocity[1], tp.ee_reference_velocity[2])};
    state.ee_target.reset();  // a target not finite is none
    if (tp.ee_reference_active && ee.position.allFinite() && ee.velocity.allFinite()) {
      state.ee_target = ee;
      state.ee_target_time = seconds(tp.utime);
    }
    if (tp.command == teleop_t::COMMAND_ESTOP) {
      enter_damping(state, out, s, {"estop", "ZIMP_TELEOP seq " + std::to_string(tp.seq)});
      return;
    }
    if (tp.command == teleop_t::COMMAND_START && state.mode == Mode::Damping) {
      state.mode = Mode::Stand;  // leave damping only when asked; the stand ramp starts again
      state.stand_from = body.q;
      state.first_utime = s.utime;
      out.events.push_back(make_event(state.event_seq++, s.utime, "safe_mode_cleared", "ZIMP_TELEOP START", {state_ref(s)}));
      return;
    }
    if (state.mode == Mode::Damping) return;
    if (tp.command == teleop_t::COMMAND_START && v.allFinite()) {
      start_walking(p, state, body, t, v, out, s);
    } else if (tp.command == teleop_t::COMMAND_STOP) {
      stop_walking(p, state, t, out, s);
    } else if (tp.command == teleop_t::COMMAND_NONE && v.allFinite() && state.mode == Mode::Walk) {
      set_walk_velocity(p, state, t, v, out, s);
    }
  }
  // An end-effector target once the stand is up: the ARMPC takes the base (the nominal has no
  // end-effector in its model).
  if (state.mode == Mode::Stand && state.ee_target && p.mpc.model == MpcModel::Armpc &&
      t - seconds(state.first_utime) >= p.stand.ramp_s) {
    hold_with_mpc(p, state, body, t, out, s);
  }
  if (p.walk.autostart_after_s >= 0 && !state.autostart_done && state.mode == Mode::Stand &&
      t - seconds(state.first_utime) >= p.walk.autostart_after_s) {
    state.autostart_done = true;
    start_walking(p, state, body, t, p.walk.velocity, out, s);
  }
}

// The robot's own limits on what is commanded. A motor saturates at its torque limit anyway, but
// the Unitree low level (and zimp-sim, as it) refuses a command whose feed-forward is far beyond
// it and keeps the previous one: one stance spike from -J^T f then loses the whole command.
void clamp_to_robot_limits(const RobotParams& r, aliengo_command_t& c) {
  for (int i = 0; i < kNumLegs * 3; ++i) {
    const int j = i % 3;
    c.tau_ff[i] = std::clamp(c.tau_ff[i], -r.torque_limit[j], r.torque_limit[j]);
    c.q_des[i] = std::clamp(c.q_des[i], r.joint_lower[j], r.joint_upper[j]);
    c.dq_des[i] = std::clamp(c.dq_des[i], -r.velocity_limit[j], r.velocity_limit[j]);
  }
}

}  // namespace

void enter_damping(ControllerState& state, ControllerOutputs& out, const aliengo_state_t& s, const SafeModeCause& cause) {
  if (state.mode != Mode::Damping) {
    out.events.push_back(make_event(state.event_seq++, s.utime, "safe_mode", cause.kind + ": " + cause.text,
                                    {state_ref(s)}));
  }
  state.mode = Mode::Damping;
  state.walk.pending_plan.reset();  // a plan being solved is not applied in damping
}

const char* to_string(Mode m) {
  switch (m) {
    case Mode::Stand: return "stand";
    case Mode::Walk: return "walk";
    case Mode::Hold: return "hold";
    case Mode::Damping: return "damping";
  }
  return "?";
}

ControllerOutputs step(const ControllerParams& p, ControllerState& state, const ControllerInputs& in, const MpcSolver& solver) {
  ControllerOutputs out;
  const aliengo_state_t& s = *in.state;
  aliengo_command_t& c = out.command;
  c.utime = s.utime;
  c.seq = state.command_seq++;
  std::vector<input_ref_t> refs{state_ref(s)};

  if (auto cause = check_state(p.safety, state.last_state, s)) {
    // An out-of-order state never moves the clock back; a stale one is the new reference.
    if (cause->kind != "out_of_order_state") state.last_state = {true, s.utime, s.seq};
    enter_damping(state, out, s, *cause);
    fill_damping_command(p.safety, s, c);
    set_inputs(c, refs);
    return out;
  }
  state.last_state = {true, s.utime, s.seq};
  const BodyState body = body_state_from(p.robot, s);
  const double t = seconds(s.utime);
  if (!state.started) {
    state.started = true;
    state.first_utime = s.utime;
    state.stand_from = body.q;
    state.ground_height = ground_estimate(p.robot, body, {true, true, true, true});
  }
  if (in.teleop != nullptr) refs.push_back(ref(channel::kTeleop, in.teleop->seq, in.teleop->utime));
  if (in.terrain != nullptr && in.terrain->seq != state.last_terrain_seq) {
    state.last_terrain_seq = in.terrain->seq;
    std::string error;
    if (auto map = TerrainMap::from_message(*in.terrain, error)) {
      state.terrain = std::move(map);
      state.terrain_ref = ref(channel::kTerrain, in.terrain->seq, in.terrain->utime);
    } else {
      // Names the map it refused, so that a replay feeds it too.
      out.events.push_back(make_event(state.event_seq++, s.utime, "terrain_rejected", error,
                                      {state_ref(s), ref(channel::kTerrain, in.terrain->seq, in.terrain->utime)}));
    }
  }
  if (state.terrain) refs.push_back(state.terrain_ref);

  if (state.mode != Mode::Damping) {
    if (auto fall = check_fall(p.robot.fall, body.position.z() - state.ground_height, tilt_from_vertical(body.rotation))) {
      enter_damping(state, out, s, *fall);
    }
  }
  handle_requests(p, state, in, body, t, out);

  if (state.mode == Mode::Stand) {
    fill_stand_command(p, state, body, t, c);
  } else if (state.mode == Mode::Walk || state.mode == Mode::Hold) {
    WalkInputs walk_in{fresh(in.arm, s, p.safety), fresh(in.wrench, s, p.safety), in.last_solve_time_s, std::nullopt,
                       in.finished_solve};
    if (state.ee_target) {
      walk_in.ee_target = state.ee_target;
      walk_in.ee_target->position += (t - state.ee_target_time) * state.ee_target->velocity;
    }
    walk_tick(p, state, body, s, walk_in, solver, t, out, refs);
  }
  if (state.mode == Mode::Damping) fill_damping_command(p.safety, s, c);

  clamp_to_robot_limits(p.robot, c);
  if (!command_is_finite(c)) {
    enter_damping(state, out, s, {"non_finite_command", "the computed command was not finite"});
    fill_damping_command(p.safety, s, c);
  }
  set_inputs(c, refs);
  return out;
}

}  // namespace zimp::controller
