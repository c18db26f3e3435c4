#pragma once
// The measured robot in the quantities the controller works with (world frame, legs FR, FL, RR, RL).

#include <array>

#include "zimp/aliengo_state_t.hpp"
#include "zimp/core/params.hpp"

namespace zimp::controller {

using Joints = Eigen::Matrix<double, 12, 1>;

struct BodyState {
  Vec3 position = Vec3::Zero();  // base origin, world
  Mat3 rotation = Mat3::Identity();  // base to world
  Vec3 rpy = Vec3::Zero();       // roll, pitch, yaw (Z-Y-X)
  Vec3 velocity = Vec3::Zero();  // base linear velocity, world
  Vec3 omega = Vec3::Zero();     // angular velocity, world
  Joints q = Joints::Zero();
  Joints dq = Joints::Zero();
  std::array<Vec3, kNumLegs> foot_base{};   // foot centres, base frame
  std::array<Vec3, kNumLegs> foot_world{};  // foot centres, world frame
};

// Requires a checked state (finite, unit quaternion: see safety.hpp).
BodyState body_state_from(const RobotParams& robot, const aliengo_state_t& s);

Vec3 rpy_from_rotation(const Mat3& r);
Vec3 leg_joints(const Joints& q, Leg leg);

}  // namespace zimp::controller
