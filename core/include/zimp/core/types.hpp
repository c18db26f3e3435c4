#pragma once
// Eigen aliases and physical constants shared by all of core/.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace zimp {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kGravity = 9.81;  // m/s^2, the value the paper and reference use
inline constexpr int kNumLegs = 4;
inline constexpr int kNumArmJoints = 3;

// Leg order of the Unitree SDK and of this project.
enum class Leg : int { FR = 0, FL = 1, RR = 2, RL = 3 };
inline constexpr std::array<const char*, kNumLegs> kLegNames = {"FR", "FL", "RR", "RL"};

// Regimes of the loaded arm, named by the damping ratio of its dominant horizontal mode.
enum class ArmRegime { UD, CD, OD };

}  // namespace zimp
