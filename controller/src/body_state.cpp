#include "zimp/controller/body_state.hpp"

#include <cmath>

#include "zimp/core/leg_kinematics.hpp"

namespace zimp::controller {

Vec3 rpy_from_rotation(const Mat3& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

Vec3 leg_joints(const Joints& q, Leg leg) { return q.segment<3>(3 * static_cast<int>(leg)); }

BodyState body_state_from(const RobotParams& robot, const aliengo_state_t& s) {
  BodyState b;
  b.position = Vec3(s.base_position[0], s.base_position[1], s.base_position[2]);
  const Quat quat(s.base_orientation[0], s.base_orientation[1], s.base_orientation[2], s.base_orientation[3]);
  b.rotation = quat.normalized().toRotationMatrix();
  b.rpy = rpy_from_rotation(b.rotation);
  b.velocity = Vec3(s.base_linear_velocity[0], s.base_linear_velocity[1], s.base_linear_velocity[2]);
  b.omega = b.rotation * Vec3(s.base_angular_velocity[0], s.base_angular_velocity[1], s.base_angular_velocity[2]);
  for (int i = 0; i < 12; ++i) {
    b.q[i] = s.q[i];
    b.dq[i] = s.dq[i];
  }
  for (int l = 0; l < kNumLegs; ++l) {
    const auto leg = static_cast<Leg>(l);
    const auto i = static_cast<std::size_t>(l);
    b.foot_base[i] = leg_foot_position(robot, leg, leg_joints(b.q, leg));
    b.foot_world[i] = b.position + b.rotation * b.foot_base[i];
  }
  return b;
}

}  // namespace zimp::controller
