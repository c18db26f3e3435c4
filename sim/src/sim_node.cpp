#include "zimp/sim/sim_node.hpp"

#include <cmath>
#include <sstream>

#include "zimp/common/sha256.hpp"

namespace zimp::sim {
namespace {

constexpr double kTerrainResolution = 0.05;  // m, the OctoMap published on ZIMP_TERRAIN
constexpr double kFlatTerrainHalfSize = 3.0;  // m, the flat slab's extent in the OctoMap

template <std::size_t N>
void copy(double (&dst)[N], const Vec3& v) {
  static_assert(N == 3);
  dst[0] = v.x();
  dst[1] = v.y();
  dst[2] = v.z();
}
void copy_quat(double (&dst)[4], const Quat& q) {
  dst[0] = q.w();
  dst[1] = q.x();
  dst[2] = q.y();
  dst[3] = q.z();
}

event_t make_event(const SimNode& node, SimNodeState& s, const std::string& kind, const std::string& text, double value) {
  event_t e;
  e.utime = sim_utime(node, s);
  e.seq = s.seq_event++;
  e.source = kNodeName;
  e.kind = kind;
  e.text = text;
  e.value = std::isfinite(value) ? value : 0.0;
  e.n_inputs = 0;
  return e;
}

std::vector<input_ref_t> applied_inputs(const SimNodeState& s) {
  return s.applied_ref ? std::vector<input_ref_t>{*s.applied_ref} : std::vector<input_ref_t>{};
}

}  // namespace

SimNode::SimNode(const Scenario& sc)
    : scenario(sc),
      plant(sc.plant_config()),
      edges(disturbance_edges(sc.disturbances)),
      tick_us(std::llround(plant.tick_seconds() * 1e6)) {}

SimNodeState make_node_state(const SimNode& node) {
  SimNodeState s;
  s.plant = make_state(node.plant);
  s.applied = limp_command();
  s.noise = make_gaussian_noise(node.scenario.noise.seed);
  return s;
}

std::int64_t sim_utime(const SimNode& node, const SimNodeState& s) { return s.tick * node.tick_us; }

SimOutputs sim_node_observe(const SimNode& node, SimNodeState& s) {
  const Plant& p = node.plant;
  const PlantState& ps = s.plant;
  const NoiseSpec& noise = node.scenario.noise;
  const std::int64_t utime = sim_utime(node, s);
  SimOutputs out;

  if (!s.terrain_sent) {
    terrain_t t;
    t.utime = utime;
    t.seq = s.seq_terrain++;
    t.source = describe(node.scenario.terrain);
    t.resolution = kTerrainResolution;
    t.octree = terrain_octree_bytes(p.height_map(), kTerrainResolution, kFlatTerrainHalfSize);
    t.n_bytes = static_cast<std::int32_t>(t.octree.size());
    t.sha256 = sha256_hex(std::string_view(reinterpret_cast<const char*>(t.octree.data()), t.octree.size()));
    out.terrain.push_back(std::move(t));
    s.terrain_sent = true;
  }
  const double now = static_cast<double>(utime) * 1e-6;
  while (s.next_edge < node.edges.size() && node.edges[s.next_edge].time <= now + 1e-9) {
    const DisturbanceEdge& e = node.edges[s.next_edge++];
    out.events.push_back(make_event(node, s, e.start ? "disturbance_start" : "disturbance_end", e.text, e.value));
  }
  if (!s.fell && has_fallen(p, ps)) {
    s.fell = true;
    out.events.push_back(make_event(node, s, "fall", "base low or tilted (the robot config's fall limits)", base_position(p, ps).z()));
  }
  for (teleop_t& t : scheduled_teleop(node.scenario.commands, s.next_command, now, utime, s.seq_teleop)) {
    s.commanded_velocity = Vec3(t.base_velocity[0], t.base_velocity[1], t.base_velocity[2]);
    out.teleop.push_back(std::move(t));
  }
  if (node.scenario.ee_reference && now >= node.scenario.ee_reference->start_s - 1e-9) {
    // Every tick from its start; a command of this tick carries it too (one message a tick, so a
    // node that keeps only the latest ZIMP_TELEOP loses neither).
    if (!s.ee_anchor) s.ee_anchor = ee_position(p, ps);
    if (out.teleop.empty()) {
      teleop_t t{};
      t.utime = utime;
      t.seq = s.seq_teleop++;
      t.command = teleop_t::COMMAND_NONE;
      for (int i = 0; i < 3; ++i) t.base_velocity[i] = s.commanded_velocity[i];
      out.teleop.push_back(t);
    }
    const EeReferencePoint r = ee_reference_at(*node.scenario.ee_reference, now);
    for (teleop_t& t : out.teleop) {
      t.ee_reference_active = true;
      copy(t.ee_reference, Vec3(*s.ee_anchor + r.offset));
      copy(t.ee_reference_velocity, r.velocity);
    }
  }

  const Vec3 arm_q = arm_positions(p, ps), arm_dq = arm_velocities(p, ps);
  out.arm.utime = utime;
  out.arm.seq = s.seq_arm++;
  for (int j = 0; j < 3; ++j) {
    out.arm.q[j] = arm_q[j] + gaussian_sample(s.noise, noise.joint_position);
    out.arm.dq[j] = arm_dq[j] + gaussian_sample(s.noise, noise.joint_velocity);
  }

  const FootContacts feet = foot_contacts(p, ps);
  sim_truth_t& t = out.truth;
  t.utime = utime;
  t.seq = s.seq_truth++;
  copy(t.ee_force, ps.ee_force);
  copy(t.ee_position, ee_position(p, ps));
  const Wrench arm_wrench = arm_mount_wrench(p, ps);
  copy(t.arm_base_force, arm_wrench.force);
  copy(t.arm_base_torque, arm_wrench.torque);
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    t.contact[l] = feet.touching[l];
    for (int k = 0; k < 3; ++k) t.contact_force[l][k] = feet.force[l][k];
  }
  copy(t.base_acceleration, ps.base_acceleration);
  copy(t.com_position, system_com(ps));
  copy(t.com_acceleration, ps.com_acceleration);
  t.total_mass = p.total_mass();
  t.inputs = applied_inputs(s);
  t.n_inputs = static_cast<std::int32_t>(t.inputs.size());

  aliengo_state_t& a = out.state;
  a.utime = utime;
  a.seq = s.seq_state++;
  a.base_source = aliengo_state_t::BASE_FROM_SIMULATOR;
  copy(a.base_position, base_position(p, ps));
  copy_quat(a.base_orientation, base_orientation(p, ps));
  copy(a.base_linear_velocity, base_linear_velocity(p, ps));
  copy(a.base_angular_velocity, base_angular_velocity(p, ps));
  copy_quat(a.imu_orientation, base_orientation(p, ps));
  const Vec3 gyro = imu_gyro(p, ps), accel = imu_accelerometer(p, ps);
  for (int k = 0; k < 3; ++k) {
    a.imu_gyro[k] = gyro[k] + gaussian_sample(s.noise, noise.gyro);
    a.imu_accel[k] = accel[k] + gaussian_sample(s.noise, noise.accelerometer);
  }
  const LegVector q = leg_positions(p, ps), dq = leg_velocities(p, ps);
  for (std::size_t i = 0; i < kNumLegJoints; ++i) {
    a.q[i] = q[i] + gaussian_sample(s.noise, noise.joint_position);
    a.dq[i] = dq[i] + gaussian_sample(s.noise, noise.joint_velocity);
    a.tau_est[i] = ps.applied_torque[i];
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    a.foot_force[l] = feet.normal_force[l];
    a.foot_contact[l] = feet.normal_force[l] > kFootContactThreshold;
  }
  a.inputs = applied_inputs(s);
  a.n_inputs = static_cast<std::int32_t>(a.inputs.size());
  return out;
}

bool sim_node_accept_command(const SimNode& node, SimNodeState& s, const aliengo_command_t& c, std::vector<event_t>& events) {
  const RobotParams& r = node.plant.config().robot;
  // Which check failed, for the event: "kp[4] outside [0, 1000]".
  std::ostringstream why;
  for (std::size_t i = 0; i < kNumLegJoints && why.tellp() == 0; ++i) {
    const int j = static_cast<int>(i % 3);
    if (!std::isfinite(c.q_des[i]) || !std::isfinite(c.dq_des[i]) || !std::isfinite(c.kp[i]) || !std::isfinite(c.kd[i]) ||
        !std::isfinite(c.tau_ff[i])) {
      why << "non-finite value in joint [" << i << "]";
    } else if (c.kp[i] < 0 || c.kp[i] > kMaxKp) {
      why << "kp[" << i << "] outside [0, " << kMaxKp << "]";
    } else if (c.kd[i] < 0 || c.kd[i] > kMaxKd) {
      why << "kd[" << i << "] outside [0, " << kMaxKd << "]";
    } else if (c.kp[i] > 0 && (c.q_des[i] < r.joint_lower[j] || c.q_des[i] > r.joint_upper[j])) {
      why << "q_des[" << i << "] outside the joint range";
    } else if (c.kd[i] > 0 && std::abs(c.dq_des[i]) > r.velocity_limit[j]) {
      why << "dq_des[" << i << "] above the velocity limit";
    } else if (std::abs(c.tau_ff[i]) > kMaxFeedForwardOverLimit * r.torque_limit[j]) {
      why << "tau_ff[" << i << "] beyond " << kMaxFeedForwardOverLimit << " x the torque limit";
    }
  }
  if (why.tellp() > 0) {
    ++s.commands_rejected;
    std::ostringstream text;
    text << channel::kAliengoCommand << " seq " << c.seq << ": " << why.str();
    events.push_back(make_event(node, s, "command_rejected", text.str(),
                                static_cast<double>(s.commands_rejected)));
    return false;
  }
  for (std::size_t i = 0; i < kNumLegJoints; ++i) {
    s.applied.q_des[i] = c.q_des[i];
    s.applied.dq_des[i] = c.dq_des[i];
    s.applied.kp[i] = c.kp[i];
    s.applied.kd[i] = c.kd[i];
    s.applied.tau_ff[i] = c.tau_ff[i];
  }
  input_ref_t ref;
  ref.channel = channel::kAliengoCommand;
  ref.seq = c.seq;
  ref.utime = c.utime;
  s.applied_ref = ref;
  ++s.commands_accepted;
  return true;
}

void sim_node_advance(const SimNode& node, SimNodeState& s) {
  const double t = static_cast<double>(sim_utime(node, s)) * 1e-6;
  step_tick(node.plant, s.plant, s.applied, disturbance_force(node.scenario.disturbances, t));
  ++s.tick;
}

bool sim_node_done(const SimNode& node, const SimNodeState& s) {
  return s.fell || static_cast<double>(sim_utime(node, s)) * 1e-6 >= node.scenario.duration - 1e-9;
}

event_t sim_end_event(const SimNode& node, SimNodeState& state, long late_ticks, long refused_packets) {
  std::ostringstream text;
  text << "sim time " << static_cast<double>(sim_utime(node, state)) * 1e-6 << " s, commands accepted "
       << state.commands_accepted << ", rejected " << state.commands_rejected;
  if (node.scenario.timing == TimingMode::Realtime) text << ", ticks without a fresh command " << late_ticks;
  if (refused_packets > 0) text << ", damaged command packets refused " << refused_packets;
  if (state.fell) text << ", fell";
  event_t e;
  e.utime = sim_utime(node, state);
  e.seq = state.seq_event++;
  e.source = kNodeName;
  e.kind = "sim_end";
  e.text = text.str();
  e.value = static_cast<double>(state.commands_rejected);
  e.n_inputs = 0;
  return e;
}

}  // namespace zimp::sim
