#include "zimp/checks/system_model.hpp"

#include <cmath>

#include "zimp/core/arm_model.hpp"
#include "zimp/core/fall.hpp"

namespace zimp::checks {

BaseState base_state(const aliengo_state_t& s) {
  BaseState b;
  b.position = Vec3(s.base_position[0], s.base_position[1], s.base_position[2]);
  Quat q(s.base_orientation[0], s.base_orientation[1], s.base_orientation[2], s.base_orientation[3]);
  if (!(q.norm() > 1e-9) || !q.coeffs().allFinite()) q = Quat::Identity();
  q.normalize();
  b.pose = {b.position, q};
  const Vec3 rpy = roll_pitch_yaw(q);
  b.roll = rpy.x();
  b.pitch = rpy.y();
  const Mat3 r = q.toRotationMatrix();
  b.tilt = tilt_from_vertical(r);
  const Vec3 specific_force(s.imu_accel[0], s.imu_accel[1], s.imu_accel[2]);
  b.acceleration_from_imu = r * specific_force + Vec3(0, 0, -kGravity);
  return b;
}

LegJoints leg_joints(const aliengo_state_t& s) {
  LegJoints q;
  for (int i = 0; i < 12; ++i) q[i] = s.q[static_cast<std::size_t>(i)];
  return q;
}

std::array<Vec3, kNumLegs> foot_contact_points(const RobotParams& robot, const aliengo_state_t& s) {
  std::array<Vec3, kNumLegs> feet = feet_in_world(robot, base_state(s).pose, leg_joints(s));
  for (Vec3& f : feet) f.z() -= robot.foot_radius;
  return feet;
}

MassPoint kinematic_system(const RobotParams& robot, const ArmParams& arm, double payload_kg, const aliengo_state_t& s,
                           const Vec3& arm_q) {
  return whole_body_com(robot, arm, payload_kg, base_state(s).pose, leg_joints(s), arm_q);
}

Vec3 arm_nominal_q(const ArmParams& arm) { return arm_nominal_configuration(arm).value_or(Vec3::Zero()); }

}  // namespace zimp::checks
