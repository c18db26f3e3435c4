#include "zimp/controller/walk_control.hpp"

#include <algorithm>
#include <cmath>

#include "zimp/channels.hpp"
#include "zimp/controller/messages.hpp"
#include "zimp/controller/plan_message.hpp"
#include "zimp/controller/swing.hpp"
#include "zimp/core/config.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::controller {
namespace {

constexpr double kTimeEps = 1e-6;  // s: utime rounding

std::size_t idx(int leg) { return static_cast<std::size_t>(leg); }

Vec2 world_velocity(const Vec3& command_base, double yaw) { return Eigen::Rotation2Dd(yaw) * command_base.head<2>(); }

// Moves p into the intersection of the polygons, each shrunk by `inset` (approximately: a few
// passes pushing it along the inward normals of the edges it violates). A segment or a point
// (fewer than three feet): the nearest point of it.
Vec2 into_polygons(const std::vector<SupportPolygon>& polys, Vec2 p, double inset) {
  for (const SupportPolygon& poly : polys) {
    const auto& v = poly.vertices;
    if (v.size() == 1) return v[0];
    if (v.size() == 2) {
      const Vec2 d = v[1] - v[0];
      const double len = d.norm();
      const double s = std::clamp((p - v[0]).dot(d) / (len * len), std::min(0.5, inset / len), std::max(0.5, 1 - inset / len));
      return v[0] + s * d;
    }
  }
  for (int pass = 0; pass < 6; ++pass) {
    for (const SupportPolygon& poly : polys) {
      const auto& v = poly.vertices;
      for (std::size_t j = 0; j < v.size(); ++j) {
        const Vec2 e = (v[(j + 1) % v.size()] - v[j]).normalized();
        const Vec2 n(-e.y(), e.x());
        const double depth = n.dot(p - v[j]) - inset;
        if (depth < 0) p -= depth * n;
      }
    }
  }
  return p;
}

int count(const Contacts& c) { return static_cast<int>(std::count(c.begin(), c.end(), true)); }

// The supports the sway reference aims the static ZMP into, for a node at time t with contacts
// `now`: the feet down now and throughout the next sway_lead_s, so the body moves over the
// coming support before a lift-off. When that is a segment whose three-foot supports before and
// after both lie on one side of it (a two-leg phase of duty 0.7 with both legs of one side, or
// of one end, in the air), both of those supports instead: they overlap in a triangle on that
// side, which keeps the margin, and sway_target decides how far toward the segment to aim. A
// diagonal segment (the supports on opposite sides: no overlap) is kept as it is: it runs under
// the body.
std::vector<Contacts> sway_supports(const ControllerParams& p, const GaitClock& clock, const Feet& feet,
                                    const Contacts& now, double t) {
  const double dt = p.mpc.dt;
  Contacts staying = now;
  for (double ahead = dt; ahead <= p.mpc.sway_lead_s + kTimeEps; ahead += dt) {
    const Contacts later = contacts_at(p.gait, clock, t + ahead);
    for (int i = 0; i < kNumLegs; ++i) staying[idx(i)] = staying[idx(i)] && later[idx(i)];
  }
  if (count(staying) != 2) return {staying};
  Contacts before = now;
  for (double back = dt; count(before) < 3 && back < 0.5 / p.gait.step_frequency_hz; back += dt) {
    before = contacts_at(p.gait, clock, t - back);
  }
  Contacts after{};
  bool past_segment = count(now) < 3;
  for (double ahead = dt; ahead < 1.0 / p.gait.step_frequency_hz; ahead += dt) {
    const Contacts later = contacts_at(p.gait, clock, t + ahead);
    if (count(later) < 3) {
      past_segment = true;
    } else if (past_segment) {
      after = later;
      break;
    }
  }
  if (count(before) != 3 || count(after) != 3) return {staying};
  // Which side of the segment a three-foot support's third foot is on.
  std::vector<Vec2> ends;
  for (int i = 0; i < kNumLegs; ++i) {
    if (staying[idx(i)]) ends.push_back(feet[idx(i)].head<2>());
  }
  const auto side = [&](const Contacts& c) {
    for (int i = 0; i < kNumLegs; ++i) {
      if (c[idx(i)] && !staying[idx(i)]) {
        const Vec2 e = ends[1] - ends[0], r = feet[idx(i)].head<2>() - ends[0];
        return e.x() * r.y() - e.y() * r.x();
      }
    }
    return 0.0;
  };
  if (side(before) * side(after) <= 0) return {staying};
  return {before, after};
}

// How far to move the CoM so that the static ZMP, now at `static_cop`, sits margin + 1 cm inside
// the supports (their overlap when there are two), aimed sway_centering of the way toward their
// centroid (load sharing). Around a two-leg segment the aim is the segment's middle while that is
// within max_sway_onto_segment of the static ZMP (a side segment: the body sways over the two
// feet that stay down), else the supports' centroid: with the payload's forward offset (0.36 m
// from the rear pair's middle with 5 kg in the circular crawl) aiming at the rear pair ran the
// body back out of the front foot's reach, and the MPC bridges the 0.1 s two-leg phase instead.
Vec2 sway_target(const ControllerParams& p, const std::vector<SupportPolygon>& polys, const Vec2& static_cop) {
  if (polys.empty()) return Vec2::Zero();
  Vec2 centroid = Vec2::Zero();
  for (const SupportPolygon& poly : polys) {
    for (const Vec2& v : poly.vertices) centroid += v / static_cast<double>(poly.vertices.size() * polys.size());
  }
  if (polys.size() == 2) {
    std::vector<Vec2> shared;
    for (const Vec2& v : polys[0].vertices) {
      for (const Vec2& u : polys[1].vertices) {
        if ((u - v).norm() < 1e-9) shared.push_back(v);
      }
    }
    if (shared.size() == 2 && (0.5 * (shared[0] + shared[1]) - static_cop).norm() <= p.mpc.max_sway_onto_segment) {
      centroid = 0.5 * (shared[0] + shared[1]);
    }
  }
  const Vec2 aim = static_cop + p.mpc.sway_centering * (centroid - static_cop);
  return into_polygons(polys, aim, p.mpc.zmp_margin + 0.01) - static_cop;
}

// Where the CoM sits so that the static centre of pressure (gravity plus the disturbance) is at
// `cop`, for a CoM `height` above the ground: the moment balance about the CoM.
Vec2 com_for_cop(const ControllerParams& p, const Disturbance& d, const Vec2& cop, double height) {
  const Vec3 ground = -(Vec3(0, 0, -p.mpc.mass * kGravity) + d.force);  // ground reaction
  const double fz = std::max(ground.z(), 1.0);
  const double dx = (d.torque.y() - height * ground.x()) / fz;
  const double dy = -(d.torque.x() + height * ground.y()) / fz;
  return cop - Vec2(dx, dy);
}

// Where the static ZMP sits relative to the CoM under gravity and the disturbance (the arm and
// payload pull it forward, 8 cm with 2 kg).
Vec2 static_zmp_offset(const ControllerParams& p, const Disturbance& d) {
  return -(com_for_cop(p, d, Vec2::Zero(), p.mpc.base_height + p.mpc.com_offset.z()));
}

// The base position footholds are placed from: the position reference (which integrates the
// commanded velocity, without the sway) less the CoM offset, moved by a share of the static ZMP
// offset so that the feet surround the ZMP rather than the trunk (the front legs would otherwise
// carry the payload alone). Not the swayed body: each step would ratchet the feet ahead of a body
// that keeps shifting back over them.
Vec3 foothold_base(const ControllerParams& p, const WalkState& w, const Disturbance& d) {
  const Vec2 offset = Eigen::Rotation2Dd(w.reference_position.z()) * p.mpc.com_offset.head<2>();
  const Vec2 xy = w.reference_position.head<2>() - offset + p.swing.foothold_zmp_shift * static_zmp_offset(p, d);
  return {xy.x(), xy.y(), 0.0};
}

// Where the hip of `leg` will be at time t_td by the current plan (the swayed body, which the
// foothold must stay within reach of), else by the body now.
Vec2 predicted_hip(const ControllerParams& p, const WalkState& w, const BodyState& body, Leg leg, double t_td) {
  Vec3 com = body.position + body.rotation * p.mpc.com_offset;
  double yaw = body.rpy.z();
  if (w.plan.valid && !w.plan.trajectory.x.empty()) {
    const int n = static_cast<int>(w.plan.trajectory.x.size());
    const int k = std::clamp(static_cast<int>(std::lround((t_td - w.plan.time) / p.mpc.dt)) - 1, 0, n - 1);
    const Eigen::VectorXd& x = w.plan.trajectory.x[static_cast<std::size_t>(k)];
    com = x.segment<3>(0);
    yaw = x[5];
  }
  const Eigen::Rotation2Dd rz(yaw);
  return com.head<2>() - rz * p.mpc.com_offset.head<2>() + rz * nominal_foot_base(p, leg).head<2>();
}

const TerrainMap* terrain(const ControllerState& state) { return state.terrain ? &*state.terrain : nullptr; }

struct Horizon {
  std::vector<SrbdStage> stages;
};

Horizon plan_horizon(const ControllerParams& p, const ControllerState& state, const BodyState& body,
                     const SrbdState& x0, const Disturbance& d, double t) {
  const WalkState& w = state.walk;
  const int n = p.mpc.horizon;
  const double dt = p.mpc.dt;
  const double yaw0 = w.reference_position.z();
  const Vec3 omega_ref(0, 0, w.velocity_command.z());
  const double z_ref = state.ground_height + p.mpc.base_height + p.mpc.com_offset.z();

  // Foot positions as the horizon proceeds: stance feet stay; a swinging foot lands on its
  // foothold; a swing that starts inside the horizon lands on a predicted foothold.
  Feet feet{};
  std::array<double, kNumLegs> swing_seen{};
  for (int i = 0; i < kNumLegs; ++i) {
    feet[idx(i)] = w.legs[idx(i)].swinging ? w.legs[idx(i)].foothold : body.foot_world[idx(i)];
    swing_seen[idx(i)] = w.legs[idx(i)].swinging ? leg_timing(p.gait, w.clock, static_cast<Leg>(i), t).swing_start : -1e300;
  }
  Vec2 sway = x0.position.head<2>() - w.reference_position.head<2>();
  if (sway.norm() > p.mpc.max_position_lead) sway *= p.mpc.max_position_lead / sway.norm();
  Horizon h;
  for (int k = 0; k < n; ++k) {
    const double tk = t + k * dt;
    SrbdStage st;
    for (int i = 0; i < kNumLegs; ++i) {
      const LegTiming lt = leg_timing(p.gait, w.clock, static_cast<Leg>(i), tk + 0.5 * dt);
      st.contact[idx(i)] = lt.contact;
      if (!lt.contact && lt.swing_start > swing_seen[idx(i)] + kTimeEps) {
        swing_seen[idx(i)] = lt.swing_start;
        const double t_td = lt.swing_start + lt.swing_duration;
        const double yaw_td = yaw0 + w.velocity_command.z() * (t_td - t);
        const Vec2 v = world_velocity(w.velocity_command, yaw_td);
        Vec3 base_td = foothold_base(p, w, d);
        base_td.head<2>() += world_velocity(w.velocity_command, yaw0) * (t_td - t);
        feet[idx(i)] = plan_foothold(p, static_cast<Leg>(i), base_td, yaw_td, v, v, state.ground_height, terrain(state));
      }
    }
    st.feet = feet;
    const double t_next = (k + 1) * dt;
    const double yaw = yaw0 + w.velocity_command.z() * t_next;
    const Vec2 v_world = world_velocity(w.velocity_command, yaw);
    Vec2 xy = w.reference_position.head<2>() + v_world * t_next;
    // Sway: move the reference CoM so that the static ZMP sits margin inside the coming support
    // (sway_supports, sway_target); the MPC sees it a horizon ahead and shifts the body before
    // the lift-off.
    const double h_com = z_ref - state.ground_height;
    const Vec2 static_cop = xy - (com_for_cop(p, d, xy, h_com) - xy);
    std::vector<SupportPolygon> polys;
    for (const Contacts& c : sway_supports(p, w.clock, feet, st.contact, tk + 0.5 * dt)) polys.push_back(support_polygon(feet, c));
    std::erase_if(polys, [](const SupportPolygon& poly) { return poly.vertices.empty(); });
    const Vec2 target = p.mpc.sway_gain * sway_target(p, polys, static_cop);
    // The sway moves from where the body is now toward each node's target with a first-order
    // lag: a smooth reference instead of steps at every change of support.
    sway += (dt / (dt + p.mpc.sway_time_constant_s)) * (target - sway);
    xy += sway;
    st.reference.position = Vec3(xy.x(), xy.y(), z_ref);
    st.reference.rpy = Vec3(0, 0, yaw);
    st.reference.velocity = Vec3(v_world.x(), v_world.y(), 0);
    st.reference.omega = omega_ref;
    st.com_linearisation = k == 0 ? x0.position : h.stages.back().reference.position;
    h.stages.push_back(st);
  }
  return h;
}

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

// Swing-leg joint targets from the foot's world trajectory (IK in the base frame).
void command_swing_leg(const ControllerParams& p, const BodyState& body, Leg leg, const SwingPoint& target,
                       aliengo_command_t& c) {
  const int l = static_cast<int>(leg);
  const Vec3 rel = target.position - body.position;
  const Vec3 foot_base = body.rotation.transpose() * rel;
  const Vec3 vel_base = body.rotation.transpose() * (target.velocity - body.velocity - body.omega.cross(rel));
  const Vec3 q_now = leg_joints(body.q, leg);
  // Out of reach (the body moved away): aim at the nearest reachable point on the way to the
  // target, not hold the joints where they are (a stretched leg that never comes down).
  std::optional<Vec3> q = leg_inverse_kinematics(p.robot, leg, foot_base);
  const Vec3 hip = p.robot.hip_position[static_cast<std::size_t>(l)];
  for (double s = 0.95; !q && s > 0.3; s -= 0.05) q = leg_inverse_kinematics(p.robot, leg, hip + s * (foot_base - hip));
  const Vec3 q_des = q ? *q : q_now;
  const Mat3 jac = leg_foot_jacobian(p.robot, leg, q_des);
  Vec3 dq_des = Vec3::Zero();
  if (std::abs(jac.determinant()) > 1e-6) dq_des = jac.inverse() * vel_base;
  for (int j = 0; j < 3; ++j) {
    c.q_des[3 * l + j] = q_des[j];
    c.dq_des[3 * l + j] = dq_des[j];
    c.kp[3 * l + j] = p.swing.gains.kp[j];
    c.kd[3 * l + j] = p.swing.gains.kd[j];
    c.tau_ff[3 * l + j] = 0.0;
  }
}

void command_stance_leg(const ControllerParams& p, const BodyState& body, Leg leg, const Vec3& force_world,
                        aliengo_command_t& c) {
  const int l = static_cast<int>(leg);
  const Vec3 q = leg_joints(body.q, leg);
  const Vec3 tau = leg_stance_torque(p.robot, leg, q, body.rotation.transpose() * force_world);
  for (int j = 0; j < 3; ++j) {
    c.q_des[3 * l + j] = q[j];
    c.dq_des[3 * l + j] = 0.0;
    c.kp[3 * l + j] = p.stance.gains.kp[j];
    c.kd[3 * l + j] = p.stance.gains.kd[j];
    c.tau_ff[3 * l + j] = tau[j];
  }
}

// The weight split evenly over the feet in contact: what the robot does without a plan.
Eigen::VectorXd static_forces(const ControllerParams& p, const Disturbance& d, const Contacts& contact) {
  int n = 0;
  for (bool c : contact) n += c ? 1 : 0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(kSrbdInputs);
  if (n == 0) return u;
  for (int i = 0; i < kNumLegs; ++i) {
    if (contact[idx(i)]) u[3 * i + 2] = expected_normal_force(p.mpc, d) / n;
  }
  return u;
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

Disturbance disturbance_from(const ControllerParams& p, const BodyState& body, const WalkInputs& in, input_ref_t& used) {
  Disturbance d;
  const Vec3 com = body.position + body.rotation * p.mpc.com_offset;
  if (p.wrench_source == WrenchSource::SimTruth && in.truth != nullptr) {
    const sim_truth_t& s = *in.truth;
    d.force = Vec3(s.arm_base_force[0], s.arm_base_force[1], s.arm_base_force[2]);
    const Vec3 mount = body.position + body.rotation * p.arm_mount;
    d.torque = Vec3(s.arm_base_torque[0], s.arm_base_torque[1], s.arm_base_torque[2]) + (mount - com).cross(d.force);
    used = ref(channel::kSimTruth, s.seq, s.utime);
  } else if (p.wrench_source == WrenchSource::Observer && in.wrench != nullptr) {
    // The observer gives the end-effector wrench; the arm and payload's weight is added at the
    // same point (a quasi-static approximation: the arm's own CoM sits nearer the mount).
    const wrench_t& w = *in.wrench;
    const Vec3 point(w.point[0], w.point[1], w.point[2]);
    d.force = Vec3(w.force[0], w.force[1], w.force[2]) + Vec3(0, 0, -p.arm_and_payload_mass * kGravity);
    d.torque = Vec3(w.torque[0], w.torque[1], w.torque[2]) + (point - com).cross(d.force);
    used = ref(channel::kWrench, w.seq, w.utime);
  }
  if (!d.force.allFinite() || !d.torque.allFinite()) {
    used = input_ref_t{};
    return {};
  }
  return d;
}

void start_walking(const ControllerParams& p, ControllerState& state, const BodyState& body, double t, const Vec3& velocity,
                   ControllerOutputs& out, const aliengo_state_t& s) {
  WalkState& w = state.walk;
  w.velocity_target = velocity;
  const bool standing = state.mode == Mode::Stand || gait_finished(p.gait, w.clock, t);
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

void stop_walking(const ControllerParams& p, ControllerState& state, double t, ControllerOutputs& out,
                  const aliengo_state_t& s) {
  if (state.mode != Mode::Walk && state.mode != Mode::Hold) return;
  WalkState& w = state.walk;
  w.velocity_target = Vec3::Zero();
  // Ramp the velocity down first; swings already started finish, no new ones start after that.
  w.clock.stop_time = t + w.velocity_command.head<2>().norm() / p.walk.max_acceleration;
  out.events.push_back(make_event(state.event_seq++, s.utime, "walk_stop", "stopping at t = " + std::to_string(w.clock.stop_time),
                                  {state_ref(s)}));
}

void walk_tick(const ControllerParams& p, ControllerState& state, const BodyState& body, const aliengo_state_t& s,
               const WalkInputs& in, const MpcSolver& solver, double t, ControllerOutputs& out,
               std::vector<input_ref_t>& refs) {
  WalkState& w = state.walk;
  const double dt_tick = std::max(0.0, t - w.last_time);
  w.last_time = t;

  // Commanded velocity: ramped toward the target (smooth start and stop).
  const Vec3 dv = w.velocity_target - w.velocity_command;
  const double max_step = p.walk.max_acceleration * dt_tick;
  w.velocity_command += dv.norm() > max_step ? Vec3(dv * (max_step / dv.norm())) : dv;
  // Position reference integrates the command but never runs far from the CoM (no wind-up).
  const SrbdState x_now = srbd_state_from(p, body);
  w.reference_position.head<2>() += world_velocity(w.velocity_command, w.reference_position.z()) * dt_tick;
  w.reference_position.z() += w.velocity_command.z() * dt_tick;
  const Vec2 lead = w.reference_position.head<2>() - x_now.position.head<2>();
  if (lead.norm() > p.mpc.max_position_lead) {
    w.reference_position.head<2>() = x_now.position.head<2>() + lead * (p.mpc.max_position_lead / lead.norm());
  }

  input_ref_t wrench_used;
  const Disturbance d = disturbance_from(p, body, in, wrench_used);

  // Gait: lift-offs and touchdowns.
  const Contacts contact = contacts_at(p.gait, w.clock, t);
  bool changed = false;
  for (int i = 0; i < kNumLegs; ++i) {
    SwingLeg& leg = w.legs[idx(i)];
    if (contact[idx(i)] == w.contacts[idx(i)]) continue;
    changed = true;
    if (!contact[idx(i)]) {
      const LegTiming lt = leg_timing(p.gait, w.clock, static_cast<Leg>(i), t);
      const double remaining = lt.swing_duration * (1 - lt.swing_phase);
      const double yaw_td = w.reference_position.z() + w.velocity_command.z() * remaining;
      Vec3 base_td = foothold_base(p, w, d);
      base_td.head<2>() += world_velocity(w.velocity_command, w.reference_position.z()) * remaining;
      leg.swinging = true;
      leg.liftoff = body.foot_world[idx(i)];
      leg.foothold = plan_foothold(p, static_cast<Leg>(i), base_td, yaw_td, world_velocity(w.velocity_command, yaw_td),
                                   body.velocity.head<2>(), state.ground_height, terrain(state));
      leg.foothold = clamp_to_reach(leg.foothold, predicted_hip(p, w, body, static_cast<Leg>(i), t + remaining),
                                    p.swing.max_reach);
    } else {
      leg.swinging = false;
    }
  }
  if (changed) state.ground_height = ground_estimate(p.robot, body, contact);
  w.contacts = contact;

  // A late solve (its time arrives on the tick after it): the plan it gave is the newest there
  // is and stays applied, but the controller says it holds, and too many in a row are a failure.
  if (in.last_solve_time_s && p.safety.solve_deadline_s > 0) {
    if (*in.last_solve_time_s > p.safety.solve_deadline_s) {
      ++w.late_solves;
      out.events.push_back(make_event(state.event_seq++, s.utime, "late_solve",
                                      std::to_string(*in.last_solve_time_s) + " s against a deadline of " +
                                          std::to_string(p.safety.solve_deadline_s) + " s",
                                      {state_ref(s)}, *in.last_solve_time_s));
      state.mode = Mode::Hold;
      if (w.late_solves > p.safety.max_solver_failures) {
        enter_damping(state, out, s, {"late_solve", std::to_string(w.late_solves) + " consecutive MPC solves over the deadline"});
        return;
      }
    } else {
      w.late_solves = 0;
    }
  }

  // The MPC at its rate, and at every contact change (so no plan assumes a foot that lifted).
  if (!wrench_used.channel.empty()) refs.push_back(wrench_used);
  if (in.arm != nullptr) refs.push_back(ref(channel::kArmState, in.arm->seq, in.arm->utime));
  if (changed || w.force_solve || w.ticks_since_solve + 1 >= p.mpc.update_every || !w.plan.valid) {
    w.force_solve = false;
    w.ticks_since_solve = 0;
    SrbdState x0 = x_now;
    // Unwrap the measured yaw next to the reference yaw.
    x0.rpy.z() = w.reference_position.z() + std::remainder(x0.rpy.z() - w.reference_position.z(), 2 * M_PI);
    const Horizon h = plan_horizon(p, state, body, x0, d, t);
    const MpcProblem prob = build_srbd_problem(p.mpc, x0, h.stages, d);
    const SolveResult result = solver.solve(prob, w.plan.valid ? shift_solution(w.plan.trajectory, t - w.plan.time, p.mpc.dt) : WarmStart{});
    out.solved = true;
    const bool ok = result.status == SolveStatus::Ok && !result.solution.empty();
    std::vector<input_ref_t> plan_refs = refs;
    plan_t msg = make_plan_message(p.mpc, solver.name(), x0, h.stages, result, s.utime, state.plan_seq++);
    set_inputs(msg, plan_refs);
    if (ok) {
      w.plan.valid = true;
      w.plan.time = t;
      w.plan.utime = s.utime;
      w.plan.seq = msg.seq;
      w.plan.trajectory = result.solution;
      w.plan.contacts.clear();
      for (const SrbdStage& st : h.stages) w.plan.contacts.push_back(st.contact);
      w.solver_failures = 0;
      state.mode = Mode::Walk;
    } else {
      ++w.solver_failures;
      out.events.push_back(make_event(state.event_seq++, s.utime, "solver_failure",
                                      std::string(to_string(result.status)) + " after " +
                                          std::to_string(result.iterations) + " iterations: " + result.message,
                                      {state_ref(s)}, w.solver_failures));
      state.mode = Mode::Hold;
      if (w.solver_failures > p.safety.max_solver_failures) {
        enter_damping(state, out, s,
                      {"solver_failure", std::to_string(w.solver_failures) + " consecutive failed MPC solves"});
      }
    }
    out.plan = msg;
  } else {
    ++w.ticks_since_solve;
  }
  if (changed) publish_gait(p, state, body, t, s.utime, refs, out);
  if (state.mode == Mode::Damping) return;

  // Forces now: the plan's node for this time (held, the last one, when it runs out); the weight
  // split over the stance feet if there has never been a plan.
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
      command_stance_leg(p, body, leg, u.segment<3>(3 * i), c);
    } else {
      const LegTiming lt = leg_timing(p.gait, w.clock, leg, t);
      const SwingLeg& sw = w.legs[idx(i)];
      command_swing_leg(p, body, leg,
                        swing_point(sw.liftoff, sw.foothold, p.gait.swing_apex_m, p.swing.touchdown_depth,
                                    lt.swing_phase, lt.swing_duration),
                        c);
    }
  }
}

}  // namespace zimp::controller
