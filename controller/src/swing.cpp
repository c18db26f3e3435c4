#include "zimp/controller/swing.hpp"

#include <algorithm>
#include <cmath>

#include "zimp/controller/foothold_edges.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::controller {

Vec3 nominal_foot_base(const ControllerParams& p, Leg leg) {
  Vec3 f = leg_foot_position(p.robot, leg, p.robot.standing_joints);
  f.y() += leg_side(leg) * p.swing.foothold_lateral_offset;
  return f;
}

Vec3 plan_foothold(const ControllerParams& p, Leg leg, const Vec3& base_at_touchdown, double yaw, const Vec2& v_des,
                   const Vec2& v_measured, double ground_z, const TerrainMap* terrain) {
  const Vec3 nominal = nominal_foot_base(p, leg);
  const Eigen::Rotation2Dd rz(yaw);
  const Vec2 hip_xy = base_at_touchdown.head<2>() + rz * nominal.head<2>();
  const double stance_time = p.gait.duty_factor / p.gait.step_frequency_hz;
  Vec2 xy = hip_xy + 0.5 * stance_time * v_des + p.swing.foothold_velocity_gain * (v_measured - v_des);
  if (terrain != nullptr) xy = foothold_off_edges(*terrain, xy, p.swing.edges);
  const double ground = terrain != nullptr ? terrain->height_at(xy.x(), xy.y()).value_or(ground_z) : ground_z;
  return {xy.x(), xy.y(), ground + p.robot.foot_radius};
}

Vec3 clamp_to_reach(const Vec3& foothold, const Vec2& hip_xy, double reach) {
  const Vec2 d = foothold.head<2>() - hip_xy;
  if (d.norm() <= reach) return foothold;
  const Vec2 xy = hip_xy + d * (reach / d.norm());
  return {xy.x(), xy.y(), foothold.z()};
}

SwingPoint swing_point(const Vec3& liftoff, const Vec3& foothold, double apex, double touchdown_depth, double phase,
                       double duration) {
  const double s = std::clamp(phase, 0.0, 1.0);
  // Quintic smoothstep: zero velocity and acceleration at both ends.
  const double h = s * s * s * (10 - 15 * s + 6 * s * s);
  const double dh = 30 * s * s * (1 - s) * (1 - s);
  const double ddh = 60 * s * (1 - s) * (1 - 2 * s);
  // Bump 64 s^3 (1 - s)^3: 1 at mid-swing, flat at both ends.
  const double u = s * (1 - s);
  const double bump = 64 * std::pow(u, 3);
  const double dbump = 192 * std::pow(u, 2) * (1 - 2 * s);
  const double ddbump = 384 * u * (1 - 2 * s) * (1 - 2 * s) - 384 * u * u;
  const Vec3 target = foothold - Vec3(0, 0, touchdown_depth);
  SwingPoint out;
  out.position = liftoff + h * (target - liftoff) + Vec3(0, 0, apex * bump);
  out.velocity = (dh * (target - liftoff) + Vec3(0, 0, apex * dbump)) / duration;
  out.acceleration = (ddh * (target - liftoff) + Vec3(0, 0, apex * ddbump)) / (duration * duration);
  return out;
}

Vec3 joint_acceleration_for_foot(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& qd, const Vec3& foot_acceleration) {
  constexpr double kStep = 1e-6;  // s along qd
  const Mat3 jac = leg_foot_jacobian(robot, leg, q);
  if (std::abs(jac.determinant()) <= kSingularFootJacobian) return Vec3::Zero();
  const Vec3 jdot_qd = (leg_foot_jacobian(robot, leg, q + kStep * qd) - leg_foot_jacobian(robot, leg, q - kStep * qd)) * qd / (2 * kStep);
  return jac.inverse() * (foot_acceleration - jdot_qd);
}

}  // namespace zimp::controller
