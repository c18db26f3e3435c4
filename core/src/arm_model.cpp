#include "zimp/core/arm_model.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace zimp {
namespace {

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

// Linear Jacobian of a point p on link `link` (1 or 2) and the link's angular Jacobian.
struct LinkJacobians {
  Mat3 linear;
  Mat3 angular;
};

LinkJacobians point_jacobians(const ArmParams& arm, const ArmPose& pose, const Vec3& q, int link, const Vec3& p) {
  const Vec3 a1 = Vec3::UnitZ();
  const Vec3 a2 = rot_z(q[0]) * Vec3::UnitY();  // pitch axes stay horizontal
  LinkJacobians j;
  j.linear.setZero();
  j.angular.setZero();
  j.linear.col(0) = a1.cross(p - arm.mount);
  j.linear.col(1) = a2.cross(p - arm.mount);
  j.angular.col(0) = a1;
  j.angular.col(1) = a2;
  if (link == 2) {
    j.linear.col(2) = a2.cross(p - pose.elbow);
    j.angular.col(2) = a2;
  }
  return j;
}

// Thin rod along its x axis: inertia about its centre, in the link frame.
Mat3 rod_inertia(double mass, double length, double radius) {
  const double transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
  return Vec3(0.5 * mass * radius * radius, transverse, transverse).asDiagonal();
}

}  // namespace

ArmPose arm_forward_kinematics(const ArmParams& arm, const Vec3& q) {
  ArmPose pose;
  pose.link1_rotation = rot_z(q[0]) * rot_y(q[1]);
  pose.link2_rotation = pose.link1_rotation * rot_y(q[2]);
  pose.elbow = arm.mount + pose.link1_rotation * Vec3(arm.link1_length, 0, 0);
  pose.end_effector = pose.elbow + pose.link2_rotation * Vec3(arm.link2_length, 0, 0);
  return pose;
}

Mat3 arm_ee_jacobian(const ArmParams& arm, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  return point_jacobians(arm, pose, q, 2, pose.end_effector).linear;
}

std::optional<Vec3> arm_inverse_kinematics(const ArmParams& arm, const Vec3& end_effector) {
  const Vec3 r = end_effector - arm.mount;
  const double yaw = std::atan2(r.y(), r.x());
  const double horizontal = std::hypot(r.x(), r.y());
  const double l1 = arm.link1_length, l2 = arm.link2_length;
  const double dist_sq = horizontal * horizontal + r.z() * r.z();
  const double cos_elbow = (dist_sq - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cos_elbow < -1.0 || cos_elbow > 1.0) return std::nullopt;
  // Elbow up: link 1 pitched up more than the target direction, elbow angle positive.
  const double q3 = std::acos(cos_elbow);
  const double target_pitch = std::atan2(-r.z(), horizontal);  // pitch that points at the target
  const double q2 = target_pitch - std::atan2(l2 * std::sin(q3), l1 + l2 * std::cos(q3));
  return Vec3(yaw, q2, q3);
}

Vec3 arm_spring_damper_torque(const ArmJointSprings& springs, const Vec3& q, const Vec3& dq) {
  return -springs.stiffness.cwiseProduct(q - springs.rest) - springs.damping.cwiseProduct(dq);
}

Mat3 arm_mass_matrix(const ArmParams& arm, double payload_kg, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  const Vec3 c1 = arm.mount + pose.link1_rotation * Vec3(0.5 * arm.link1_length, 0, 0);
  const Vec3 c2 = pose.elbow + pose.link2_rotation * Vec3(0.5 * arm.link2_length, 0, 0);
  const LinkJacobians j1 = point_jacobians(arm, pose, q, 1, c1);
  const LinkJacobians j2 = point_jacobians(arm, pose, q, 2, c2);
  const LinkJacobians je = point_jacobians(arm, pose, q, 2, pose.end_effector);
  const Mat3 i1 = pose.link1_rotation * rod_inertia(arm.link1_mass, arm.link1_length, arm.link_radius) *
                  pose.link1_rotation.transpose();
  const Mat3 i2 = pose.link2_rotation * rod_inertia(arm.link2_mass, arm.link2_length, arm.link_radius) *
                  pose.link2_rotation.transpose();
  return arm.link1_mass * j1.linear.transpose() * j1.linear + j1.angular.transpose() * i1 * j1.angular +
         arm.link2_mass * j2.linear.transpose() * j2.linear + j2.angular.transpose() * i2 * j2.angular +
         payload_kg * je.linear.transpose() * je.linear;
}

Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q) {
  return arm_gravity_torque(arm, payload_kg, q, Vec3(0, 0, -kGravity));
}

Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q, const Vec3& g) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  const Vec3 c1 = arm.mount + pose.link1_rotation * Vec3(0.5 * arm.link1_length, 0, 0);
  const Vec3 c2 = pose.elbow + pose.link2_rotation * Vec3(0.5 * arm.link2_length, 0, 0);
  return point_jacobians(arm, pose, q, 1, c1).linear.transpose() * (arm.link1_mass * g) +
         point_jacobians(arm, pose, q, 2, c2).linear.transpose() * (arm.link2_mass * g) +
         point_jacobians(arm, pose, q, 2, pose.end_effector).linear.transpose() * (payload_kg * g);
}

Mat3 arm_gravity_torque_gradient(const ArmParams& arm, double payload_kg, const Vec3& q) {
  // Central differences of a smooth trigonometric function: error ~1e-10 at this step.
  constexpr double h = 1e-6;
  Mat3 grad;
  for (int i = 0; i < 3; ++i) {
    Vec3 dq = Vec3::Zero();
    dq[i] = h;
    grad.col(i) = (arm_gravity_torque(arm, payload_kg, q + dq) - arm_gravity_torque(arm, payload_kg, q - dq)) / (2 * h);
  }
  return 0.5 * (grad + grad.transpose());  // the Hessian of a potential is symmetric
}

Vec3 arm_momentum_velocity_term(const ArmParams& arm, double payload_kg, const Vec3& q, const Vec3& dq) {
  constexpr double h = 1e-6;  // central differences, as for the gravity gradient
  Vec3 term;
  for (int i = 0; i < 3; ++i) {
    Vec3 step = Vec3::Zero();
    step[i] = h;
    const Mat3 dm = (arm_mass_matrix(arm, payload_kg, q + step) - arm_mass_matrix(arm, payload_kg, q - step)) / (2 * h);
    term[i] = 0.5 * dq.dot(dm * dq);
  }
  return term;
}

Vec3 arm_rest_for_equilibrium(const ArmParams& arm, double payload_kg, const Vec3& stiffness, const Vec3& q_nominal) {
  return q_nominal - arm_gravity_torque(arm, payload_kg, q_nominal).cwiseQuotient(stiffness);
}

std::optional<Vec3> arm_nominal_configuration(const ArmParams& arm) {
  return arm_inverse_kinematics(arm, arm.nominal_ee);
}

}  // namespace zimp
