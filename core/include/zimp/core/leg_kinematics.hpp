#pragma once
// Aliengo leg kinematics in the base frame. Joints: hip (abduction, axis x), thigh (axis y),
// calf (axis y); the foot centre sits calf_length below the calf joint.

#include <optional>

#include "zimp/core/params.hpp"

namespace zimp {

// +1 for left legs (FL, RL), -1 for right legs: the sign of the thigh's lateral offset.
int leg_side(Leg leg);

Vec3 leg_foot_position(const RobotParams& robot, Leg leg, const Vec3& q);
Mat3 leg_foot_jacobian(const RobotParams& robot, Leg leg, const Vec3& q);

// Knee-backward solution (calf angle negative, as in the standing pose); nullopt when the
// point is out of reach.
std::optional<Vec3> leg_inverse_kinematics(const RobotParams& robot, Leg leg, const Vec3& foot);

// Stance torque of one leg for a ground reaction force f (force of the ground on the foot,
// base frame): tau = -J^T f, the force the leg must push with.
Vec3 leg_stance_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& ground_force);

}  // namespace zimp
