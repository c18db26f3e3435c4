#include "zimp/core/fall.hpp"
#include "zimp/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "zimp/core/arm_model.hpp"

namespace zimp::sim {
namespace {

constexpr const char* kModelFile = "aliengo_passive_arm.xml";
constexpr double kContactThreshold = 1.0;  // N: below this a touching foot carries nothing

std::unique_ptr<mjModel, ModelDeleter> compile(const std::string& xml) {
  // MuJoCo's virtual file system: the model never touches the disk.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot hold the model");
  }
  const int index = mj_findFileVFS(vfs.get(), kModelFile);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(kModelFile, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo model: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

int id_of(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw std::logic_error("generated model lacks " + name);
  return id;
}

Vec3 to_vec3(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }

// The trunk's orientation in the world at the positions of the last forward pass (MuJoCo's xmat
// is row-major).
Mat3 trunk_rotation(const Plant& plant, const mjData& d) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * plant.trunk_body);
}

// Which side of a contact the foot is on: MuJoCo's contact normal points from geom1 to geom2
// and mj_contactForce gives the force geom1 exerts on geom2 in the contact frame.
int foot_of(const Plant& plant, int geom) {
  for (int l = 0; l < kNumLegs; ++l) {
    if (plant.foot_geom[static_cast<std::size_t>(l)] == geom) return l;
  }
  return -1;
}

void observe(const Plant& plant, PlantState& s, double dt, bool first) {
  const mjModel& m = plant.model();
  mjData* d = s.data.get();
  mj_forward(&m, d);
  mj_subtreeVel(&m, d);
  mj_rnePostConstraint(&m, d);  // interaction forces: the arm's wrench on the trunk, the fixed base's support
  const Vec3 v = to_vec3(d->subtree_linvel);  // world body: the whole system
  s.com_acceleration = first ? Vec3::Zero() : Vec3((v - s.com_velocity) / dt);
  s.com_velocity = v;
  const Vec3 l = to_vec3(d->subtree_angmom);
  s.angular_momentum_rate = first ? Vec3::Zero() : Vec3((l - s.angular_momentum) / dt);
  s.angular_momentum = l;
  const Vec3 vb = base_linear_velocity(plant, s);
  s.base_acceleration = first ? Vec3::Zero() : Vec3((vb - s.base_velocity) / dt);
  s.base_velocity = vb;
}

}  // namespace

Plant::Plant(PlantConfig config) : config_(std::move(config)) {
  if (!(config_.timestep > 0.0) || config_.substeps < 1) throw std::invalid_argument("plant: timestep and substeps must be positive");
  height_map_ = make_height_map(config_.terrain);
  mjcf_ = make_mjcf(config_, height_map_);
  model_ = compile(mjcf_);
  mjModel& m = *model_;
  if (height_map_.rows > 0) {
    // MuJoCo normalises height-field data to [0, 1] of the elevation range; row 0 is at -y.
    const double lo = height_map_.min(), range = std::max(height_map_.max() - lo, 1e-6);
    for (std::size_t i = 0; i < height_map_.heights.size(); ++i) {
      m.hfield_data[i] = static_cast<float>((height_map_.heights[i] - lo) / range);
    }
  }
  const char* parts[3] = {"hip", "thigh", "calf"};
  for (int l = 0; l < kNumLegs; ++l) {
    const std::string n = kLegNames[static_cast<std::size_t>(l)];
    for (int j = 0; j < 3; ++j) {
      const std::size_t i = static_cast<std::size_t>(3 * l + j);
      const int jid = id_of(m, mjOBJ_JOINT, n + "_" + parts[j] + "_joint");
      leg_qpos[i] = m.jnt_qposadr[jid];
      leg_dof[i] = m.jnt_dofadr[jid];
      leg_actuator[i] = id_of(m, mjOBJ_ACTUATOR, n + "_" + parts[j]);
    }
    foot_geom[static_cast<std::size_t>(l)] = id_of(m, mjOBJ_GEOM, n + "_foot");
  }
  const char* arm_joints[3] = {"arm_yaw", "arm_pitch", "arm_elbow"};
  for (std::size_t j = 0; j < 3; ++j) {
    const int jid = id_of(m, mjOBJ_JOINT, arm_joints[j]);
    arm_qpos[j] = m.jnt_qposadr[jid];
    arm_dof[j] = m.jnt_dofadr[jid];
  }
  trunk_body = id_of(m, mjOBJ_BODY, "trunk");
  // The arm's body on the trunk: its own link 0 where the arm has one (the lab's), else link 1.
  arm_body = mj_name2id(&m, mjOBJ_BODY, "arm_link0") >= 0 ? id_of(m, mjOBJ_BODY, "arm_link0") : id_of(m, mjOBJ_BODY, "arm_link1");
  ee_body = id_of(m, mjOBJ_BODY, "arm_link2");
  ee_site = id_of(m, mjOBJ_SITE, "ee");
  imu_site = id_of(m, mjOBJ_SITE, "imu");
  root_qpos = config_.fixed_base ? -1 : m.jnt_qposadr[id_of(m, mjOBJ_JOINT, "root")];
  accel_sensor_adr = m.sensor_adr[id_of(m, mjOBJ_SENSOR, "imu_accel")];
  gyro_sensor_adr = m.sensor_adr[id_of(m, mjOBJ_SENSOR, "imu_gyro")];
  for (int b = 0; b < m.nbody; ++b) total_mass_ += m.body_mass[b];
}

JointCommand limp_command() { return JointCommand{}; }

PlantState make_state(const Plant& plant) {
  const mjModel& m = plant.model();
  PlantState s;
  s.data.reset(mj_makeData(&m));
  mjData* d = s.data.get();
  const RobotParams& r = plant.config().robot;
  for (std::size_t i = 0; i < kNumLegJoints; ++i) d->qpos[plant.leg_qpos[i]] = r.standing_joints[static_cast<int>(i % 3)];
  for (std::size_t j = 0; j < 3; ++j) d->qpos[plant.arm_qpos[j]] = plant.config().arm_setup.q_nominal[static_cast<int>(j)];
  observe(plant, s, plant.tick_seconds(), true);
  // No step has been integrated yet: the accelerometer at the starting state.
  s.imu_specific_force = to_vec3(d->sensordata + plant.accel_sensor_adr);
  return s;
}

LegVector low_level_torque(const Plant& plant, const JointCommand& c, const LegVector& q, const LegVector& dq) {
  const Vec3& limit = plant.config().robot.torque_limit;
  LegVector tau{};
  for (std::size_t i = 0; i < kNumLegJoints; ++i) {
    const double t = c.kp[i] * (c.q_des[i] - q[i]) + c.kd[i] * (c.dq_des[i] - dq[i]) + c.tau_ff[i];
    const double lim = limit[static_cast<int>(i % 3)];
    tau[i] = std::clamp(t, -lim, lim);
  }
  return tau;
}

void step_tick(const Plant& plant, PlantState& s, const JointCommand& command, const Vec3& ee_force) {
  const mjModel& m = plant.model();
  mjData* d = s.data.get();
  s.ee_force = ee_force;
  Vec3 specific_force_sum = Vec3::Zero();
  for (int k = 0; k < plant.config().substeps; ++k) {
    s.applied_torque = low_level_torque(plant, command, leg_positions(plant, s), leg_velocities(plant, s));
    for (std::size_t i = 0; i < kNumLegJoints; ++i) d->ctrl[plant.leg_actuator[i]] = s.applied_torque[i];
    // The disturbance acts at the end-effector point: a body force at the link's CoM plus the
    // moment of its offset. (Through xfrc_applied, not qfrc_applied, so MuJoCo's interaction
    // forces, e.g. the fixed base's support wrench, see it as an external force.)
    mjtNum* xfrc = d->xfrc_applied + 6 * plant.ee_body;
    const Vec3 arm_offset = to_vec3(d->site_xpos + 3 * plant.ee_site) - to_vec3(d->xipos + 3 * plant.ee_body);
    const Vec3 moment = arm_offset.cross(ee_force);
    for (int i = 0; i < 3; ++i) {
      xfrc[i] = ee_force[i];
      xfrc[3 + i] = moment[i];
    }
    // What mj_step does, minus the work already done: the positions and velocities have not
    // changed since the last forward pass (the readout of the previous tick or the previous
    // substep's), so only the actuation, acceleration and constraint stages are recomputed.
    mj_forwardSkip(&m, d, mjSTAGE_VEL, 1);
    const Vec3 velocity_before = base_linear_velocity(plant, s);
    const Mat3 rotation_before = trunk_rotation(plant, *d);
    mj_Euler(&m, d);
    const Vec3 acceleration = (base_linear_velocity(plant, s) - velocity_before) / m.opt.timestep;
    specific_force_sum += rotation_before.transpose() * (acceleration - to_vec3(m.opt.gravity));
    if (k + 1 < plant.config().substeps) {
      mj_fwdPosition(&m, d);
      mj_fwdVelocity(&m, d);
    }
  }
  s.imu_specific_force = specific_force_sum / plant.config().substeps;
  observe(plant, s, plant.tick_seconds(), false);
}

FootContacts foot_contacts(const Plant& plant, const PlantState& s) {
  const mjModel& m = plant.model();
  const mjData* d = s.data.get();
  FootContacts out;
  std::array<Vec3, kNumLegs> moment_point;  // sum of p * |f_n| for the weighted contact point
  for (std::size_t l = 0; l < kNumLegs; ++l) out.force[l] = moment_point[l] = Vec3::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int foot1 = foot_of(plant, c.geom1), foot2 = foot_of(plant, c.geom2);
    const int foot = foot1 >= 0 ? foot1 : foot2;
    if (foot < 0) continue;
    mjtNum local[6];
    mj_contactForce(&m, d, i, local);
    // Contact frame rows: normal, tangent 1, tangent 2 (world). World force geom1 -> geom2.
    Vec3 f = Vec3::Zero();
    for (int r = 0; r < 3; ++r) f += local[r] * to_vec3(c.frame + 3 * r);
    if (foot1 >= 0) f = -f;  // the foot is geom1: it receives the opposite force
    const std::size_t l = static_cast<std::size_t>(foot);
    out.force[l] += f;
    out.normal_force[l] += local[0];
    moment_point[l] += local[0] * to_vec3(c.pos);
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    out.touching[l] = out.normal_force[l] > kContactThreshold;
    out.point[l] = out.normal_force[l] > 0 ? Vec3(moment_point[l] / out.normal_force[l])
                                           : to_vec3(d->geom_xpos + 3 * plant.foot_geom[l]);
  }
  return out;
}

Vec2 centre_of_pressure(const FootContacts& c, double ground_height) {
  // Moment balance about the plane: p = sum(p_i f_iz - (z_i - h) f_ixy) / sum f_iz.
  double fz = 0.0;
  Vec2 num = Vec2::Zero();
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Vec3& p = c.point[l];
    const Vec3& f = c.force[l];
    fz += f.z();
    num += Vec2(p.x() * f.z() - (p.z() - ground_height) * f.x(), p.y() * f.z() - (p.z() - ground_height) * f.y());
  }
  if (std::abs(fz) < 1e-9) return Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  return num / fz;
}

LegVector leg_positions(const Plant& plant, const PlantState& s) {
  LegVector q{};
  for (std::size_t i = 0; i < kNumLegJoints; ++i) q[i] = s.data->qpos[plant.leg_qpos[i]];
  return q;
}
LegVector leg_velocities(const Plant& plant, const PlantState& s) {
  LegVector dq{};
  for (std::size_t i = 0; i < kNumLegJoints; ++i) dq[i] = s.data->qvel[plant.leg_dof[i]];
  return dq;
}
Vec3 arm_positions(const Plant& plant, const PlantState& s) {
  return Vec3(s.data->qpos[plant.arm_qpos[0]], s.data->qpos[plant.arm_qpos[1]], s.data->qpos[plant.arm_qpos[2]]);
}
Vec3 arm_velocities(const Plant& plant, const PlantState& s) {
  return Vec3(s.data->qvel[plant.arm_dof[0]], s.data->qvel[plant.arm_dof[1]], s.data->qvel[plant.arm_dof[2]]);
}
Vec3 base_position(const Plant& plant, const PlantState& s) { return to_vec3(s.data->xpos + 3 * plant.trunk_body); }
Quat base_orientation(const Plant& plant, const PlantState& s) {
  const mjtNum* q = s.data->xquat + 4 * plant.trunk_body;
  return Quat(q[0], q[1], q[2], q[3]);
}
// MuJoCo's free joint: linear velocity in the world frame, angular velocity in the body frame.
Vec3 base_linear_velocity(const Plant& plant, const PlantState& s) {
  if (plant.root_qpos < 0) return Vec3::Zero();
  return to_vec3(s.data->qvel);
}
Vec3 base_angular_velocity(const Plant& plant, const PlantState& s) {
  if (plant.root_qpos < 0) return Vec3::Zero();
  return to_vec3(s.data->qvel + 3);
}
Vec3 imu_accelerometer(const Plant&, const PlantState& s) { return s.imu_specific_force; }
Vec3 imu_gyro(const Plant& plant, const PlantState& s) { return to_vec3(s.data->sensordata + plant.gyro_sensor_adr); }
Vec3 ee_position(const Plant& plant, const PlantState& s) { return to_vec3(s.data->site_xpos + 3 * plant.ee_site); }
Vec3 system_com(const PlantState& s) { return to_vec3(s.data->subtree_com); }

Wrench base_support_wrench(const Plant& plant, const PlantState& s) {
  // cfrc_int: the force the parent (the world) exerts on the trunk's subtree, as (torque, force)
  // about the subtree's CoM (MuJoCo's com-based frame), gravity included through cacc.
  const mjtNum* w = s.data->cfrc_int + 6 * plant.trunk_body;
  const Vec3 c = to_vec3(s.data->subtree_com + 3 * plant.model().body_rootid[plant.trunk_body]);
  Wrench out;
  out.force = Vec3(w[3], w[4], w[5]);
  out.torque = Vec3(w[0], w[1], w[2]) + c.cross(out.force);
  return out;
}

Wrench arm_mount_wrench(const Plant& plant, const PlantState& s) {
  // cfrc_int of the arm's first link: the trunk's force on the arm, about the root's subtree CoM.
  const mjtNum* w = s.data->cfrc_int + 6 * plant.arm_body;
  const Vec3 c = to_vec3(s.data->subtree_com + 3 * plant.model().body_rootid[plant.arm_body]);
  const Vec3 mount = to_vec3(s.data->xpos + 3 * plant.arm_body);
  const Vec3 f(w[3], w[4], w[5]);
  const Vec3 torque_at_mount = Vec3(w[0], w[1], w[2]) + (c - mount).cross(f);
  return {-f, -torque_at_mount};
}

bool has_fallen(const Plant& plant, const PlantState& s) {
  const Vec3 p = base_position(plant, s);
  const double ground = plant.height_map().rows > 0 ? plant.height_map().height_at(p.x(), p.y()) : 0.0;
  return zimp::has_fallen(plant.config().robot.fall, p.z() - ground, tilt_from_vertical(base_orientation(plant, s).toRotationMatrix()));
}

}  // namespace zimp::sim
