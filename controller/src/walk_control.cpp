// Walking, the tick: velocity ramp and position reference, the gait's lift-offs and touchdowns
// (walk_footholds), the MPC at its rate over the horizon (walk_horizon, walk_sway), and the leg
// commands from the plan's forces (walk_legs).
#include "zimp/controller/walk_control.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "zimp/controller/walk_contacts.hpp"
#include "walk_footholds.hpp"
#include "walk_horizon.hpp"
#include "walk_legs.hpp"
#include "zimp/channels.hpp"
#include "zimp/controller/armpc_model.hpp"
#include "zimp/controller/messages.hpp"
#include "zimp/controller/plan_message.hpp"
#include "zimp/core/config.hpp"

namespace zimp::controller {
namespace {

constexpr double kTimeEps = 1e-6;  // s: utime rounding

std::size_t idx(int leg) { return static_cast<std::size_t>(leg); }

void publish_gait(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, int64_t utime,
                  const std::vector<input_ref_t>& refs, ControllerOutputs& out) {
  gait_t g;
  g.utime = utime;
  g.seq = state.gait_seq++;
  g.gait = zimp::to_string(p.gait.type);
  g.phase = gait_phase(p.gait, state.walk.clock, t);
  g.step_frequency_hz = p.gait.step_frequency_hz;
  g.duty_factor = p.gait.duty_factor;
  for (int i = 0; i < kNumLegs; ++i) {
    const LegTiming lt = leg_timing(p.gait, state.walk.clock, static_cast<Leg>(i), t);
    g.contact[i] = lt.contact;
    g.swing_phase[i] = lt.swing_phase;
    const Vec3 f = state.walk.legs[idx(i)].swinging ? state.walk.legs[idx(i)].foothold : body.foot_world[idx(i)];
    for (int j = 0; j < 3; ++j) g.footholds[i][j] = f[j];
  }
  set_inputs(g, refs);
  out.gait = g;
}

// Commanded velocity ramped toward the target (smooth start and stop), plus the heading-frame
// trim that removes the steady-state error of the measured velocity; the position reference
// integrates it but never runs far from the CoM (no wind-up).
void advance_reference(const ControllerParams& p, WalkState& w, const SrbdState& x_now, double t, double dt_tick) {
  const Vec3 dv = w.velocity_target - w.velocity_ramped;
  const double max_step = p.walk.max_acceleration * dt_tick;
  w.velocity_ramped += dv.norm() > max_step ? Vec3(dv * (max_step / dv.norm())) : dv;
  // Only while stepping: in the four-foot start the body cannot follow, and the integral would wind up.
  if (t >= w.clock.start_time) {
    w.velocity_trim = velocity_trim(p.walk, w.velocity_target, w.velocity_ramped, w.velocity_trim, x_now, dt_tick);
  }
  if (w.velocity_target.isZero()) w.velocity_trim.setZero();
  w.velocity_command = w.velocity_ramped;
  w.velocity_command.head<2>() += w.velocity_trim;
  w.reference_position.head<2>() += world_velocity(w.velocity_command, w.reference_position.z()) * dt_tick;
  w.reference_position.z() += w.velocity_command.z() * dt_tick;
  const Vec2 lead = w.reference_position.head<2>() - x_now.position.head<2>();
  if (lead.norm() > p.mpc.max_position_lead) {
    w.reference_position.head<2>() = x_now.position.head<2>() + lead * (p.mpc.max_position_lead / lead.norm());
  }
  // The same for yaw: a turn the body lags must not wind the reference (and the footholds, which
  // take its yaw) up beyond the measured yaw.
  const double yaw_lead = std::remainder(w.reference_position.z() - x_now.rpy.z(), 2 * M_PI);
  if (std::abs(yaw_lead) > p.mpc.max_yaw_lead) {
    w.reference_position.z() -= yaw_lead - std::copysign(p.mpc.max_yaw_lead, yaw_lead);
  }
}

// A late solve (its time arrives on the tick after it): the plan it gave is the newest there
// is and stays applied, but the controller says it holds, and too many in a row are a failure.
// False when that sent the controller to damping.
bool check_solve_deadline(const ControllerParams& p, ControllerState& state, const aliengo_state_t& s, const WalkInputs& in,
                          ControllerOutputs& out) {
  WalkState& w = state.walk;
  if (!in.last_solve_time_s || p.safety.solve_deadline_s <= 0) return true;
  if (*in.last_solve_time_s <= p.safety.solve_deadline_s) {
    w.late_solves = 0;
    return true;
  }
  ++w.late_solves;
  out.events.push_back(make_event(state.event_seq++, s.utime, "late_solve",
                                  std::to_string(*in.last_solve_time_s) + " s against a deadline of " +
                                      std::to_string(p.safety.solve_deadline_s) + " s",
                                  {state_ref(s)}, *in.last_solve_time_s));
  state.mode = Mode::Hold;
  if (w.late_solves > p.safety.max_solver_failures) {
    enter_damping(state, out, s, {"late_solve", std::to_string(w.late_solves) + " consecutive MPC solves over the deadline"});
    return false;
  }
  return true;
}

// One MPC solve over the horizon from the state now; a good plan replaces the current one, a
// failed one holds it (and too many in a row go to damping).
// The nominal's problem, or the ARMPC's from the arm's encoders (at rest when there are none
// fresh) and the observer's end-effector force (when it is the wrench source).
MpcProblem build_problem(const ControllerParams& p, const SrbdState& x0, const Horizon& h, const Disturbance& d,
                         const WalkInputs& in) {
  if (p.mpc.model == MpcModel::Srbd) return build_srbd_problem(p.mpc, x0, h.stages, d);
  ArmJointState arm{p.armpc.rest_pose, Vec3::Zero()};
  if (in.arm != nullptr) {
    const ArmJointState measured{Vec3(in.arm->q[0], in.arm->q[1], in.arm->q[2]), Vec3(in.arm->dq[0], in.arm->dq[1], in.arm->dq[2])};
    if (measured.q.allFinite() && measured.dq.allFinite()) arm = measured;
  }
  Vec3 ee_force = Vec3::Zero();
  if (p.wrench_source == WrenchSource::Observer && in.wrench != nullptr) {
    const Vec3 f(in.wrench->force[0], in.wrench->force[1], in.wrench->force[2]);
    if (f.allFinite()) ee_force = f;
  }
  MpcProblem prob = build_armpc_problem(p.mpc, p.armpc, x0, arm, h.stages, ee_force);
  if (in.ee_target && !p.armpc.w_ee.isZero()) add_end_effector_cost(prob, p.mpc, p.armpc, arm, h.stages, *in.ee_target);
  return prob;
}

// A solved plan (its solution, good or not) into the walk: a good one replaces the current plan,
// a failed one holds it (and too many in a row go to damping). `s` is the tick applying it.
void apply_plan(const ControllerParams& p, ControllerState& state, const PlanAsked& asked, const SolveResult& result,
                const std::string& solver_name, const aliengo_state_t& s, ControllerOutputs& out) {
  WalkState& w = state.walk;
  const bool ok = result.status == SolveStatus::Ok && !result.solution.empty();
  plan_t msg = make_plan_message(p.mpc, solver_name, asked.x0, asked.stages, result, asked.utime, asked.seq);
  set_inputs(msg, asked.refs);
  if (!msg.arm_state.empty() && asked.problem_x0.size() == kArmpcStates) {  // node 0: the measured arm
    for (int i = 0; i < 6; ++i) msg.arm_state[0][static_cast<std::size_t>(i)] = asked.problem_x0[kSrbdStates + i];
  }
  if (ok) {
    w.plan.valid = true;
    w.plan.time = asked.time;
    w.plan.utime = asked.utime;
    w.plan.seq = msg.seq;
    w.plan.trajectory = result.solution;
    w.plan.contacts.clear();
    for (const SrbdStage& st : asked.stages) w.plan.contacts.push_back(st.contact);
    w.solver_failures = 0;
    state.mode = Mode::Walk;
  } else {
    ++w.solver_failures;
    out.events.push_back(make_event(state.event_seq++, s.utime, "solver_failure",
                                    std::string(to_string(result.status)) + " after " + std::to_string(result.iterations) +
                                        " iterations: " + result.message,
                                    {state_ref(s)}, w.solver_failures));
    state.mode = Mode::Hold;
    if (w.solver_failures > p.safety.max_solver_failures) {
      enter_damping(state, out, s, {"solver_failure", std::to_string(w.solver_failures) + " consecutive failed MPC solves"});
    }
  }
  out.plan = std::move(msg);
}

// One MPC problem over the horizon from the state now: solved and applied here, or (with
// mpc.apply_after_ticks) handed to the shell's solve beside the ticks and applied when its
// solution comes back.
void update_plan(const ControllerParams& p, ControllerState& state, const BodyState& body, const aliengo_state_t& s,
                 const SrbdState& x_now, const Disturbance& d, const WalkInputs& in, const MpcSolver& solver, double t,
                 ControllerOutputs& out, const std::vector<input_ref_t>& refs) {
  WalkState& w = state.walk;
  w.force_solve = false;
  w.ticks_since_solve = 0;
  SrbdState x0 = x_now;
  // Unwrap the measured yaw next to the reference yaw.
  x0.rpy.z() = w.reference_position.z() + std::remainder(x0.rpy.z() - w.reference_position.z(), 2 * M_PI);
  // The sway aims the static ZMP: the arm's static weight, never the observer's end-effector
  // force (a 1 Hz force swung the reference with it; Table I sinusoid violations 2.1 -> 0.9 %
  // for the nominal on the observer, 2.8 -> 1.8 % for the ARMPC on it, one seed).
  Horizon h = plan_horizon(p, state, body, x0, static_arm_wrench(p, body), t);
  MpcProblem prob = build_problem(p, x0, h, d, in);
  WarmStart warm = w.plan.valid ? shift_solution(w.plan.trajectory, t - w.plan.time, p.mpc.dt) : WarmStart{};
  PlanAsked asked{x0, std::move(h.stages), t, s.utime, state.plan_seq++, refs, prob.x0};
  if (p.mpc.apply_after_ticks == 0) {
    const SolveResult result = solver.solve(prob, warm);
    out.solved = true;
    apply_plan(p, state, asked, result, solver.name(), s, out);
    return;
  }
  out.solve_request = SolveRequest{asked.seq, std::move(prob), std::move(warm)};
  w.pending_plan = PendingPlan{std::move(asked), 0};
}

// The plan asked for apply_after_ticks ago: applied when the shell gives its solution, dropped
// (a failed solve) when the tick it was due passes without one.
void apply_pending_plan(const ControllerParams& p, ControllerState& state, const aliengo_state_t& s, const WalkInputs& in,
                        const MpcSolver& solver, ControllerOutputs& out) {
  WalkState& w = state.walk;
  if (!w.pending_plan) return;
  const bool solved = in.finished_solve != nullptr && in.finished_solve->plan_seq == w.pending_plan->asked.seq;
  if (!solved && ++w.pending_plan->ticks <= p.mpc.apply_after_ticks) return;
  const PendingPlan pending = std::move(*w.pending_plan);
  w.pending_plan.reset();
  SolveResult none;
  if (!solved) {
    none.status = SolveStatus::Failed;
    none.message = "no solution by its tick (" + std::to_string(p.mpc.apply_after_ticks) + " after it was asked for)";
  }
  apply_plan(p, state, pending.asked, solved ? in.finished_solve->result : none, solver.name(), s, out);
}

// Forces now: the plan's node for this time (held, the last one, when it runs out); the weight
// split over the stance feet if there has never been a plan. Stance legs apply them, swing legs
// follow their trajectories.
void command_legs(const ControllerParams& p, ControllerState& state, const BodyState& body, const Disturbance& d,
                  const Contacts& contact, double t, ControllerOutputs& out, std::vector<input_ref_t>& refs) {
  const WalkState& w = state.walk;
  Eigen::VectorXd u = static_forces(p, d, contact);
  if (w.plan.valid) {
    const int n = static_cast<int>(w.plan.trajectory.u.size());
    const int j = std::clamp(static_cast<int>(std::floor((t - w.plan.time) / p.mpc.dt + kTimeEps)), 0, n - 1);
    u = w.plan.trajectory.u[static_cast<std::size_t>(j)];
    refs.push_back(ref(channel::kPlan, w.plan.seq, w.plan.utime));
  }
  aliengo_command_t& c = out.command;
  c.mode = state.mode == Mode::Hold ? aliengo_command_t::MODE_HOLD : aliengo_command_t::MODE_WALK;
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    if (contact[idx(i)]) {
      set_leg_command(c, leg, stance_leg_command(p, body, leg, u.segment<3>(3 * i)));
    } else if (const auto& late = w.late_since[idx(i)]) {
      set_leg_command(c, leg, swing_leg_command(p, body, leg, late_reach_point(p, w.legs[idx(i)], t - *late)));
    } else {
      const LegTiming lt = leg_timing(p.gait, w.clock, leg, t);
      const SwingLeg& sw = w.legs[idx(i)];
      const SwingPoint target =
          swing_point(sw.liftoff, sw.foothold, p.gait.swing_apex_m, p.swing.touchdown_depth, lt.swing_phase, lt.swing_duration);
      set_leg_command(c, leg, swing_leg_command(p, body, leg, target));
    }
  }
}

}  // namespace

double ground_estimate(const RobotParams& robot, const BodyState& body, const Contacts& contact) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < kNumLegs; ++i) {
    if (!contact[idx(i)]) continue;
    sum += body.foot_world[idx(i)].z();
    ++n;
  }
  return n > 0 ? sum / n - robot.foot_radius : body.position.z() - robot.standing_height;
}

SrbdState srbd_state_from(const ControllerParams& p, const BodyState& body) {
  return {body.position + body.rotation * p.mpc.com_offset, body.rpy, body.velocity, body.omega};
}

Disturbance static_arm_wrench(const ControllerParams& p, const BodyState& body) {
  if (p.wrench_source == WrenchSource::None) return {};
  const Vec3 com = body.position + body.rotation * p.mpc.com_offset;
  const Vec3 arm_com = body.position + body.rotation * p.arm_load.com;
  Disturbance d;
  d.force = Vec3(0, 0, -p.arm_load.mass * kGravity);
  d.torque = (arm_com - com).cross(d.force);
  return d;
}

Disturbance disturbance_from(const ControllerParams& p, const BodyState& body, const WalkInputs& in, input_ref_t& used) {
  Disturbance d = static_arm_wrench(p, body);
  if (p.wrench_source == WrenchSource::Observer && in.wrench != nullptr) {
    // The observer's end-effector wrench on top of the arm's static weight (world, its torque
    // about its point).
    const wrench_t& w = *in.wrench;
    const Vec3 com = body.position + body.rotation * p.mpc.com_offset;
    const Vec3 point(w.point[0], w.point[1], w.point[2]);
    const Vec3 f(w.force[0], w.force[1], w.force[2]);
    d.force += f;
    d.torque += Vec3(w.torque[0], w.torque[1], w.torque[2]) + (point - com).cross(f);
    used = ref(channel::kWrench, w.seq, w.utime);
  }
  if (!d.force.allFinite() || !d.torque.allFinite()) {
    used = input_ref_t{};
    return {};
  }
  return d;
}

namespace {

// The direction a command steps in: its larger horizontal component's (base frame); a command
// without one (a turn in place, stand) keeps the current one.
StepDirection step_direction(const Vec3& velocity, StepDirection current) {
  const double vx = velocity.x(), vy = velocity.y();
  if (vx == 0.0 && vy == 0.0) return current;
  if (std::abs(vx) >= std::abs(vy)) return vx > 0 ? StepDirection::Forward : StepDirection::Backward;
  return vy > 0 ? StepDirection::Left : StepDirection::Right;
}

// While stepping, a command that needs the other sequence: stop (the ramp down, the swings under
// way finish) and walk again with it from four feet down (walk_tick).
bool change_sequence_later(const ControllerParams& p, ControllerState& state, double t, const Vec3& velocity,
                           ControllerOutputs& out, const aliengo_state_t& s) {
  WalkState& w = state.walk;
  if (step_direction(velocity, w.clock.direction) == w.clock.direction) return false;
  if (!w.restart_velocity) stop_walking(p, state, t, out, s);
  w.restart_velocity = velocity;
  return true;
}

}  // namespace

void start_walking(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, const Vec3& velocity,
                   ControllerOutputs& out, const aliengo_state_t& s) {
  WalkState& w = state.walk;
  const bool standing = state.mode == Mode::Stand || gait_finished(p.gait, w.clock, t);
  if (!standing && change_sequence_later(p, state, t, velocity, out, s)) return;
  w.restart_velocity.reset();
  w.velocity_target = velocity;
  if (state.mode == Mode::Stand) {
    w = WalkState{};
    w.velocity_target = velocity;
    const SrbdState x0 = srbd_state_from(p, body);
    w.reference_position = Vec3(x0.position.x(), x0.position.y(), body.rpy.z());
    w.last_time = t;
    state.mode = Mode::Walk;
  }
  if (standing) {
    w.clock.start_time = t + p.walk.start_delay_s;
    w.clock.stop_time = std::numeric_limits<double>::infinity();
    w.clock.direction = step_direction(velocity, w.clock.direction);
  } else {
    w.clock.stop_time = std::numeric_limits<double>::infinity();  // a pending stop is cancelled
  }
  w.force_solve = true;
  out.events.push_back(make_event(state.event_seq++, s.utime, "walk_start",
                                  "gait " + std::string(zimp::to_string(p.gait.type)) + ", velocity " +
                                      std::to_string(velocity.x()) + " " + std::to_string(velocity.y()) + " " +
                                      std::to_string(velocity.z()),
                                  {state_ref(s)}, velocity.x()));
}

void hold_with_mpc(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, ControllerOutputs& out,
                   const aliengo_state_t& s) {
  start_walking(p, state, body, t, Vec3::Zero(), out, s);
  state.walk.clock.stop_time = t;  // no swing ever starts: four feet down, the MPC on the forces
}

Vec2 velocity_trim(const WalkParams& p, const Vec3& target, const Vec3& ramped, const Vec2& trim, const SrbdState& x_now,
                   double dt) {
  if (target.isZero()) return Vec2::Zero();
  // The measured velocity in the heading frame (the measured yaw's).
  const Vec2 measured = Eigen::Rotation2Dd(-x_now.rpy.z()) * x_now.velocity.head<2>();
  const Vec2 next = trim + p.velocity_trim_gain * (ramped.head<2>() - measured) * dt;
  return next.cwiseMax(-p.velocity_trim_limit).cwiseMin(p.velocity_trim_limit);
}

void set_walk_velocity(const ControllerParams& p, ControllerState& state, double t, const Vec3& velocity,
                       ControllerOutputs& out, const aliengo_state_t& s) {
  WalkState& w = state.walk;
  if (gait_finished(p.gait, w.clock, t) || !change_sequence_later(p, state, t, velocity, out, s)) {
    if (w.restart_velocity) {
      w.restart_velocity = velocity;  // still changing sequence: the newest command is the one to start with
    } else {
      w.velocity_target = velocity;
    }
  }
}

void stop_walking(const ControllerParams& p, ControllerState& state, double t, ControllerOutputs& out,
                  const aliengo_state_t& s) {
  if (state.mode != Mode::Walk && state.mode != Mode::Hold) return;
  WalkState& w = state.walk;
  w.restart_velocity.reset();
  w.velocity_target = Vec3::Zero();
  // Ramp the velocity down first; swings already started finish, no new ones start after that.
  w.clock.stop_time = t + w.velocity_ramped.head<2>().norm() / p.walk.max_acceleration;
  out.events.push_back(make_event(state.event_seq++, s.utime, "walk_stop", "stopping at t = " + std::to_string(w.clock.stop_time),
                                  {state_ref(s)}));
}

void walk_tick(const ControllerParams& p, ControllerState& state, const BodyState& body, const aliengo_state_t& s,
               const WalkInputs& in, const MpcSolver& solver, double t, ControllerOutputs& out,
               std::vector<input_ref_t>& refs) {
  WalkState& w = state.walk;
  if (w.restart_velocity && gait_finished(p.gait, w.clock, t)) {
    const Vec3 v = *w.restart_velocity;
    start_walking(p, state, body, t, v, out, s);  // four feet down: the other sequence from here
  }
  const double dt_tick = std::max(0.0, t - w.last_time);
  w.last_time = t;
  const SrbdState x_now = srbd_state_from(p, body);
  advance_reference(p, w, x_now, t, dt_tick);

  input_ref_t wrench_used;
  const Disturbance d = disturbance_from(p, body, in, wrench_used);

  const Contacts contact = sensed_contacts(p, w, contacts_at(p.gait, w.clock, t), reported_contacts(s), t);
  const bool changed = update_swing_legs(p, state, body, d, contact, t);
  if (changed) state.ground_height = ground_estimate(p.robot, body, contact);
  w.contacts = contact;

  if (w.pending_plan) {
    apply_pending_plan(p, state, s, in, solver, out);
    if (state.mode == Mode::Damping) {
      if (changed) publish_gait(p, state, body, t, s.utime, refs, out);
      return;
    }
  }
  if (!check_solve_deadline(p, state, s, in, out)) return;

  // The MPC at its rate, and at every contact change (so no plan assumes a foot that lifted);
  // while a plan is being solved beside the ticks, the next waits for it.
  if (!wrench_used.channel.empty()) refs.push_back(wrench_used);
  if (in.arm != nullptr) refs.push_back(ref(channel::kArmState, in.arm->seq, in.arm->utime));
  const bool due = changed || w.force_solve || w.ticks_since_solve + 1 >= p.mpc.update_every || !w.plan.valid;
  if (due && !w.pending_plan) {
    update_plan(p, state, body, s, x_now, d, in, solver, t, out, refs);
  } else {
    if (changed) w.force_solve = true;
    ++w.ticks_since_solve;
  }
  if (changed) publish_gait(p, state, body, t, s.utime, refs, out);
  if (state.mode == Mode::Damping) return;
  command_legs(p, state, body, d, contact, t, out, refs);
}

}  // namespace zimp::controller
