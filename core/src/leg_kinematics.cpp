#include "zimp/core/leg_kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace zimp {
namespace {

// Foot position in the hip's abduction frame (before the hip rotation), plus its partials.
struct PlanarFoot {
  Vec3 position;
  Vec3 d_thigh;
  Vec3 d_calf;
};

PlanarFoot planar_foot(const RobotParams& robot, Leg leg, double q_thigh, double q_calf) {
  const double l1 = robot.thigh_length, l2 = robot.calf_length;
  const double s2 = std::sin(q_thigh), c2 = std::cos(q_thigh);
  const double s23 = std::sin(q_thigh + q_calf), c23 = std::cos(q_thigh + q_calf);
  PlanarFoot f;
  f.position = Vec3(-l1 * s2 - l2 * s23, leg_side(leg) * robot.thigh_offset, -l1 * c2 - l2 * c23);
  f.d_thigh = Vec3(-l1 * c2 - l2 * c23, 0.0, l1 * s2 + l2 * s23);
  f.d_calf = Vec3(-l2 * c23, 0.0, l2 * s23);
  return f;
}

Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }

}  // namespace

int leg_side(Leg leg) { return (leg == Leg::FL || leg == Leg::RL) ? 1 : -1; }

Vec3 leg_foot_position(const RobotParams& robot, Leg leg, const Vec3& q) {
  const PlanarFoot f = planar_foot(robot, leg, q[1], q[2]);
  return robot.hip_position[static_cast<int>(leg)] + rot_x(q[0]) * f.position;
}

Mat3 leg_foot_jacobian(const RobotParams& robot, Leg leg, const Vec3& q) {
  const PlanarFoot f = planar_foot(robot, leg, q[1], q[2]);
  const Mat3 r = rot_x(q[0]);
  Mat3 j;
  j.col(0) = Vec3::UnitX().cross(r * f.position);  // rotation about the hip's x axis
  j.col(1) = r * f.d_thigh;
  j.col(2) = r * f.d_calf;
  return j;
}

std::optional<Vec3> leg_inverse_kinematics(const RobotParams& robot, Leg leg, const Vec3& foot) {
  const Vec3 r = foot - robot.hip_position[static_cast<int>(leg)];
  const double d = leg_side(leg) * robot.thigh_offset;
  const double yz_sq = r.y() * r.y() + r.z() * r.z();
  if (yz_sq < d * d) return std::nullopt;
  const double z_plane = -std::sqrt(yz_sq - d * d);  // foot below the thigh joint
  const double q_hip = std::atan2(r.z(), r.y()) - std::atan2(z_plane, d);

  const double l1 = robot.thigh_length, l2 = robot.calf_length;
  const double u = -r.x(), w = -z_plane;  // target measured from the thigh's -z axis
  const double cos_knee = (u * u + w * w - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cos_knee < -1.0 - 1e-12 || cos_knee > 1.0 + 1e-12) return std::nullopt;
  const double q_calf = -std::acos(std::clamp(cos_knee, -1.0, 1.0));
  const double q_thigh = std::atan2(u, w) - std::atan2(l2 * std::sin(q_calf), l1 + l2 * std::cos(q_calf));
  // Wrap the hip angle into (-pi, pi].
  return Vec3(std::remainder(q_hip, 2.0 * M_PI), q_thigh, q_calf);
}

Vec3 leg_stance_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& ground_force) {
  return -leg_foot_jacobian(robot, leg, q).transpose() * ground_force;
}

}  // namespace zimp
