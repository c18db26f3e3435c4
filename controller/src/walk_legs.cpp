#include "walk_legs.hpp"

#include <cmath>
#include <optional>

#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp::controller {
namespace {

// A swing target out of reach is pulled toward the hip, from kReachStart of the way down to
// kReachEnd in steps of kReachStep, until the inverse kinematics has a solution.
constexpr double kReachStart = 0.95;
constexpr double kReachEnd = 0.3;
constexpr double kReachStep = 0.05;

}  // namespace

LegCommand stance_leg_command(const ControllerParams& p, const BodyState& body, Leg leg, const Vec3& force_world) {
  LegCommand c;
  c.q_des = leg_joints(body.q, leg);
  c.kp = p.stance.gains.kp;
  c.kd = p.stance.gains.kd;
  c.tau_ff = leg_stance_torque(p.robot, leg, c.q_des, body.rotation.transpose() * force_world);
  // The actuators' own damping would take its torque out of the forces asked for.
  if (p.stance.damping_compensation) c.tau_ff += p.robot.joint_damping.cwiseProduct(leg_joints(body.dq, leg));
  return c;
}

LegCommand swing_leg_command(const ControllerParams& p, const BodyState& body, Leg leg, const SwingPoint& target) {
  const Vec3 rel = target.position - body.position;
  const Vec3 foot_base = body.rotation.transpose() * rel;
  const Vec3 vel_base = body.rotation.transpose() * (target.velocity - body.velocity - body.omega.cross(rel));
  // Out of reach: aim at the nearest reachable point on the way to the target, not hold the
  // joints where they are (a stretched leg that never comes down).
  std::optional<Vec3> q = leg_inverse_kinematics(p.robot, leg, foot_base);
  const Vec3 hip = p.robot.hip_position[static_cast<std::size_t>(leg)];
  for (double s = kReachStart; !q && s > kReachEnd; s -= kReachStep) q = leg_inverse_kinematics(p.robot, leg, hip + s * (foot_base - hip));
  LegCommand c;
  c.q_des = q ? *q : leg_joints(body.q, leg);
  const Mat3 jac = leg_foot_jacobian(p.robot, leg, c.q_des);
  const bool regular = std::abs(jac.determinant()) > kSingularFootJacobian;
  if (regular) c.dq_des = jac.inverse() * vel_base;
  c.kp = p.swing.gains.kp;
  c.kd = p.swing.gains.kd;
  const Vec3 q_measured = leg_joints(body.q, leg);
  if (p.swing.gravity_feedforward) {
    c.tau_ff = -leg_gravity_torque(p.robot, leg, q_measured, body.rotation.transpose() * Vec3(0, 0, -kGravity));
  }
  if (p.swing.inertia_feedforward && regular) {
    // Along the path's acceleration in the base frame. The base's own acceleration and turning
    // are left out: 0.5-1 m/s^2 RMS in a crawl (checks/README.md "Fig. 5c-d") beside the path's
    // 5-15 m/s^2. M and C at the measured joints, like the weight's part: the torque the leg as it
    // is needs to move along the planned velocity and acceleration.
    const Vec3 acc_base = body.rotation.transpose() * target.acceleration;
    const Vec3 qdd = joint_acceleration_for_foot(p.robot, leg, c.q_des, c.dq_des, acc_base);
    c.tau_ff += leg_inertial_torque(p.robot, leg, q_measured, c.dq_des, qdd);
  }
  return c;
}

Eigen::VectorXd static_forces(const ControllerParams& p, const Disturbance& d, const Contacts& contact) {
  int n = 0;
  for (bool c : contact) n += c ? 1 : 0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(kSrbdInputs);
  if (n == 0) return u;
  for (int i = 0; i < kNumLegs; ++i) {
    if (contact[static_cast<std::size_t>(i)]) u[3 * i + 2] = expected_normal_force(p.mpc, d) / n;
  }
  return u;
}

}  // namespace zimp::controller
