#include "zimp/core/whole_body.hpp"

#include <array>
#include <cmath>

#include "zimp/core/arm_model.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp {
namespace {

Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

bool is_hind(Leg leg) { return leg == Leg::RR || leg == Leg::RL; }

Vec3 leg_joints(const LegJoints& q, int leg) { return q.segment<3>(3 * leg); }

void add(MassPoint& total, double mass, const Vec3& com) {
  const double m = total.mass + mass;
  if (m <= 0) return;
  total.com = (total.com * total.mass + com * mass) / m;
  total.mass = m;
}

MassPoint robot_com_base(const RobotParams& robot, const LegJoints& q) {
  MassPoint total{robot.trunk.mass, robot.trunk.com};
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    for (LegLink link : {LegLink::Hip, LegLink::Thigh, LegLink::Calf}) {
      const RigidLink l = mirrored_leg_link(robot, leg, link);
      const Frame f = leg_link_frame(robot, leg, link, leg_joints(q, i));
      add(total, l.mass, f.origin + f.rotation * l.com);
    }
  }
  return total;
}

// The arm's links and payload (base frame), added to `total` in the same order everywhere so
// that the checks' whole-body figures and the controller's static arm agree bit for bit.
void add_arm(MassPoint& total, const ArmParams& arm, double payload_kg, const Vec3& q_arm) {
  const ArmPose pose = arm_forward_kinematics(arm, q_arm);
  if (arm.link0.mass > 0) add(total, arm.link0.mass, arm_link_com(arm, pose, 0));
  add(total, arm.link1.mass, arm_link_com(arm, pose, 1));
  add(total, arm.link2.mass, arm_link_com(arm, pose, 2));
  if (payload_kg > 0) add(total, payload_kg, pose.payload);
}

MassPoint to_world(const MassPoint& p, const BasePose& base) {
  return {p.mass, base.position + base.orientation.normalized() * p.com};
}

}  // namespace

RigidLink mirrored_leg_link(const RobotParams& robot, Leg leg, LegLink link) {
  RigidLink l = link == LegLink::Hip ? robot.hip : link == LegLink::Thigh ? robot.thigh : robot.calf;
  if (leg_side(leg) > 0) l.com.y() = -l.com.y();
  if (link == LegLink::Hip && is_hind(leg)) l.com.x() = -l.com.x();
  return l;
}

Frame leg_link_frame(const RobotParams& robot, Leg leg, LegLink link, const Vec3& q) {
  Frame f;
  f.origin = robot.hip_position[static_cast<int>(leg)];
  f.rotation = rot_x(q[0]);
  if (link == LegLink::Hip) return f;
  f.origin += f.rotation * Vec3(0, leg_side(leg) * robot.thigh_offset, 0);
  f.rotation = f.rotation * rot_y(q[1]);
  if (link == LegLink::Thigh) return f;
  f.origin += f.rotation * Vec3(0, 0, -robot.thigh_length);
  f.rotation = f.rotation * rot_y(q[2]);
  return f;
}

namespace {

constexpr std::array<LegLink, 3> kLegLinks = {LegLink::Hip, LegLink::Thigh, LegLink::Calf};

// Each link's frame and its joint's axis (base frame): hip about x, thigh and knee about y.
struct LegJointFrames {
  std::array<Frame, 3> frames;
  std::array<Vec3, 3> axes;
};

LegJointFrames leg_joint_frames(const RobotParams& robot, Leg leg, const Vec3& q) {
  LegJointFrames f;
  for (std::size_t j = 0; j < 3; ++j) {
    f.frames[j] = leg_link_frame(robot, leg, kLegLinks[j], q);
    f.axes[j] = f.frames[j].rotation * (j == 0 ? Vec3::UnitX() : Vec3::UnitY());
  }
  return f;
}

}  // namespace

Vec3 leg_gravity_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& gravity_base) {
  const auto [frames, axes] = leg_joint_frames(robot, leg, q);
  Vec3 tau = Vec3::Zero();
  for (std::size_t l = 0; l < 3; ++l) {
    const RigidLink link = mirrored_leg_link(robot, leg, kLegLinks[l]);
    const Vec3 com = frames[l].origin + frames[l].rotation * link.com;
    const Vec3 weight = link.mass * gravity_base;
    for (std::size_t j = 0; j <= l; ++j) tau[static_cast<int>(j)] += axes[j].cross(com - frames[j].origin).dot(weight);
  }
  return tau;
}

Mat3 leg_mass_matrix(const RobotParams& robot, Leg leg, const Vec3& q) {
  const auto [frames, axes] = leg_joint_frames(robot, leg, q);
  Mat3 m = robot.armature.asDiagonal();
  for (std::size_t l = 0; l < 3; ++l) {
    const RigidLink link = mirrored_leg_link(robot, leg, kLegLinks[l]);
    const Vec3 com = frames[l].origin + frames[l].rotation * link.com;
    Mat3 jv = Mat3::Zero(), jw = Mat3::Zero();  // the link CoM's velocity and the link's angular velocity per joint rate
    for (std::size_t j = 0; j <= l; ++j) {
      jv.col(static_cast<int>(j)) = axes[j].cross(com - frames[j].origin);
      jw.col(static_cast<int>(j)) = axes[j];
    }
    const Mat3 inertia = frames[l].rotation * link.inertia.asDiagonal() * frames[l].rotation.transpose();
    m += link.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
  }
  return m;
}

Vec3 leg_inertial_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& qd, const Vec3& qdd) {
  constexpr double kStep = 1e-6;  // rad: central differences of M, accurate to ~1e-10 of its size here
  std::array<Mat3, 3> dm;         // dM / dq_k
  for (int k = 0; k < 3; ++k) {
    const Vec3 h = kStep * Vec3::Unit(k);
    dm[static_cast<std::size_t>(k)] = (leg_mass_matrix(robot, leg, q + h) - leg_mass_matrix(robot, leg, q - h)) / (2 * kStep);
  }
  // (C qd)_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k
  Vec3 velocity_term = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) velocity_term[i] += dm[static_cast<std::size_t>(k)].row(i).dot(qd) * qd[k];
    velocity_term[i] -= 0.5 * qd.dot(dm[static_cast<std::size_t>(i)] * qd);
  }
  return leg_mass_matrix(robot, leg, q) * qdd + velocity_term;
}

std::array<Vec3, kNumLegs> feet_in_world(const RobotParams& robot, const BasePose& base, const LegJoints& q) {
  std::array<Vec3, kNumLegs> feet;
  const Quat r = base.orientation.normalized();
  for (int i = 0; i < kNumLegs; ++i) {
    feet[static_cast<std::size_t>(i)] = base.position + r * leg_foot_position(robot, static_cast<Leg>(i), leg_joints(q, i));
  }
  return feet;
}

MassPoint robot_com(const RobotParams& robot, const BasePose& base, const LegJoints& q_legs) {
  return to_world(robot_com_base(robot, q_legs), base);
}

MassPoint whole_body_com(const RobotParams& robot, const ArmParams& arm, double payload_kg, const BasePose& base,
                         const LegJoints& q_legs, const Vec3& q_arm) {
  MassPoint total = robot_com_base(robot, q_legs);
  add_arm(total, arm, payload_kg, q_arm);
  return to_world(total, base);
}

MassPoint arm_com_base(const ArmParams& arm, double payload_kg, const Vec3& q_arm) {
  MassPoint total;
  add_arm(total, arm, payload_kg, q_arm);
  return total;
}

Vec3 roll_pitch_yaw(const Quat& q) {
  const Mat3 r = q.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

}  // namespace zimp
