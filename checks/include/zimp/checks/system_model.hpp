#pragma once
// From a logged ALIENGO_STATE to the quantities the checks need, through core/whole_body.hpp.

#include "zimp/channels.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp::checks {

struct BaseState {
  BasePose pose;
  double roll = 0.0, pitch = 0.0;  // rad, Z-Y-X
  double tilt = 0.0;               // rad, base z axis from world z
  // Trunk acceleration in the world from the IMU's specific force: a = R f + g. Used as the
  // CoM acceleration when the simulator's truth is absent (legs and arm move little relative to it).
  Vec3 acceleration_from_imu = Vec3::Zero();
  Vec3 position = Vec3::Zero();
};
BaseState base_state(const aliengo_state_t& s);

LegJoints leg_joints(const aliengo_state_t& s);

// Contact points in the world: foot centres moved down by the foot radius.
std::array<Vec3, kNumLegs> foot_contact_points(const RobotParams& robot, const aliengo_state_t& s);

// Robot + arm + payload from kinematics (hardware logs).
MassPoint kinematic_system(const RobotParams& robot, const ArmParams& arm, double payload_kg, const aliengo_state_t& s,
                           const Vec3& arm_q);

// The arm's nominal joints (before any ARM_STATE arrives); zeros if the nominal pose is unreachable.
Vec3 arm_nominal_q(const ArmParams& arm);

}  // namespace zimp::checks
