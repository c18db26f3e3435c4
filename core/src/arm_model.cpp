#include "zimp/core/arm_model.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace zimp {
namespace {

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

// Linear Jacobian of a point p on link `link` (0, 1 or 2) and the link's angular Jacobian.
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
  j.angular.col(0) = a1;
  if (link >= 1) {
    j.linear.col(1) = a2.cross(p - pose.pitch_joint);
    j.angular.col(1) = a2;
  }
  if (link == 2) {
    j.linear.col(2) = a2.cross(p - pose.elbow);
    j.angular.col(2) = a2;
  }
  return j;
}

const ArmLink& link_of(const ArmParams& arm, int link) { return link == 0 ? arm.link0 : link == 1 ? arm.link1 : arm.link2; }

const Mat3& rotation_of(const ArmPose& pose, int link) {
  return link == 0 ? pose.link0_rotation : link == 1 ? pose.link1_rotation : pose.link2_rotation;
}

// A link with no mass adds nothing (this project's link 0); skipping it keeps the sums bit for bit.
bool has_mass(const ArmLink& l) { return l.mass > 0.0 || !l.inertia.isZero(0.0); }

// The pitch (downward positive) of a link-frame vector in the arm's pitch plane.
double pitch_of(const Vec3& v) { return std::atan2(-v.z(), v.x()); }

}  // namespace

namespace {

ArmLink uniform_rod(double mass, double length, double radius) {
  ArmLink l;
  l.mass = mass;
  l.com = Vec3(0.5 * length, 0, 0);
  const double transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
  l.inertia = Vec3(0.5 * mass * radius * radius, transverse, transverse).asDiagonal();
  return l;
}

}  // namespace

void set_rod_links(ArmParams& arm, double link1_length, double link2_length, double link1_mass, double link2_mass) {
  arm.pitch_offset = Vec3::Zero();
  arm.link0 = ArmLink{};
  arm.link1 = uniform_rod(link1_mass, link1_length, arm.link_radius);
  arm.link2 = uniform_rod(link2_mass, link2_length, arm.link_radius);
  arm.elbow_offset = Vec3(link1_length, 0, 0);
  arm.ee_offset = Vec3(link2_length, 0, 0);
  arm.payload_offset = arm.ee_offset;
}

Vec3 arm_link_com(const ArmParams& arm, const ArmPose& pose, int link) {
  const Vec3& origin = link == 0 ? arm.mount : link == 1 ? pose.pitch_joint : pose.elbow;
  return origin + rotation_of(pose, link) * link_of(arm, link).com;
}

ArmPose arm_forward_kinematics(const ArmParams& arm, const Vec3& q) {
  ArmPose pose;
  pose.link0_rotation = rot_z(q[0]);
  pose.link1_rotation = rot_z(q[0]) * rot_y(q[1]);
  pose.link2_rotation = pose.link1_rotation * rot_y(q[2]);
  pose.pitch_joint = arm.mount + pose.link0_rotation * arm.pitch_offset;
  pose.elbow = pose.pitch_joint + pose.link1_rotation * arm.elbow_offset;
  pose.end_effector = pose.elbow + pose.link2_rotation * arm.ee_offset;
  pose.payload = pose.elbow + pose.link2_rotation * arm.payload_offset;
  return pose;
}

Mat3 arm_ee_jacobian(const ArmParams& arm, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  return point_jacobians(arm, pose, q, 2, pose.end_effector).linear;
}

std::optional<Vec3> arm_inverse_kinematics(const ArmParams& arm, const Vec3& end_effector) {
  const Vec3 r = end_effector - arm.mount;
  const double yaw = std::atan2(r.y(), r.x());
  // In link 0's pitch plane, from joint 2: a two-link arm whose links point at fixed pitches
  // (beta1, beta2) in their own frames (zero for this project's rods along x).
  const double horizontal = std::hypot(r.x(), r.y()) - arm.pitch_offset.x();
  const double vertical = r.z() - arm.pitch_offset.z();
  const double l1 = arm.elbow_offset.norm(), l2 = arm.ee_offset.norm();
  const double beta1 = pitch_of(arm.elbow_offset), beta2 = pitch_of(arm.ee_offset);
  const double dist_sq = horizontal * horizontal + vertical * vertical;
  const double cos_elbow = (dist_sq - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (cos_elbow < -1.0 || cos_elbow > 1.0) return std::nullopt;
  const double elbow = std::acos(cos_elbow);
  const double target_pitch = std::atan2(-vertical, horizontal);  // pitch that points at the target
  const double link1_pitch = target_pitch - std::atan2(l2 * std::sin(elbow), l1 + l2 * std::cos(elbow));
  return Vec3(yaw, link1_pitch - beta1, elbow - beta2 + beta1);
}

std::array<ArmPoint, 4> arm_points(const ArmParams& arm, double payload_kg, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  std::array<ArmPoint, 4> out;
  for (int link = 0; link < 3; ++link) {
    ArmPoint& p = out[static_cast<std::size_t>(link)];
    p.mass = link_of(arm, link).mass;
    p.position = arm_link_com(arm, pose, link);
    p.jacobian = point_jacobians(arm, pose, q, link, p.position).linear;
  }
  out[3] = {payload_kg, pose.payload, point_jacobians(arm, pose, q, 2, pose.payload).linear};
  return out;
}

Vec3 arm_field_at_mount(const Vec3& specific_force, const Vec3& gyro, const Vec3& mount) {
  return -specific_force - gyro.cross(gyro.cross(mount));
}

Vec3 arm_spring_damper_torque(const ArmJointSprings& springs, const Vec3& q, const Vec3& dq) {
  return -springs.stiffness.cwiseProduct(q - springs.rest) - springs.damping.cwiseProduct(dq);
}

Mat3 arm_mass_matrix(const ArmParams& arm, double payload_kg, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  const LinkJacobians j1 = point_jacobians(arm, pose, q, 1, arm_link_com(arm, pose, 1));
  const LinkJacobians j2 = point_jacobians(arm, pose, q, 2, arm_link_com(arm, pose, 2));
  const LinkJacobians jp = point_jacobians(arm, pose, q, 2, pose.payload);
  const Mat3 i1 = pose.link1_rotation * arm.link1.inertia * pose.link1_rotation.transpose();
  const Mat3 i2 = pose.link2_rotation * arm.link2.inertia * pose.link2_rotation.transpose();
  Mat3 m = arm.link1.mass * j1.linear.transpose() * j1.linear + j1.angular.transpose() * i1 * j1.angular +
           arm.link2.mass * j2.linear.transpose() * j2.linear + j2.angular.transpose() * i2 * j2.angular +
           payload_kg * jp.linear.transpose() * jp.linear;
  if (has_mass(arm.link0)) {
    const LinkJacobians j0 = point_jacobians(arm, pose, q, 0, arm_link_com(arm, pose, 0));
    const Mat3 i0 = pose.link0_rotation * arm.link0.inertia * pose.link0_rotation.transpose();
    m += arm.link0.mass * j0.linear.transpose() * j0.linear + j0.angular.transpose() * i0 * j0.angular;
  }
  return m;
}

ArmRotationalInertia arm_rotational_inertia(const ArmParams& arm, const Vec3& q) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  ArmRotationalInertia out;
  const auto add = [&](int link, const Mat3& rotation, const ArmLink& params) {
    if (!has_mass(params)) return;
    const Mat3 inertia = rotation * params.inertia * rotation.transpose();
    out.total += inertia;
    out.joint_map += inertia * point_jacobians(arm, pose, q, link, arm_link_com(arm, pose, link)).angular;
  };
  add(0, pose.link0_rotation, arm.link0);
  add(1, pose.link1_rotation, arm.link1);
  add(2, pose.link2_rotation, arm.link2);
  return out;
}

Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q) {
  return arm_gravity_torque(arm, payload_kg, q, Vec3(0, 0, -kGravity));
}

Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q, const Vec3& g) {
  const ArmPose pose = arm_forward_kinematics(arm, q);
  Vec3 tau = point_jacobians(arm, pose, q, 1, arm_link_com(arm, pose, 1)).linear.transpose() * (arm.link1.mass * g) +
             point_jacobians(arm, pose, q, 2, arm_link_com(arm, pose, 2)).linear.transpose() * (arm.link2.mass * g) +
             point_jacobians(arm, pose, q, 2, pose.payload).linear.transpose() * (payload_kg * g);
  if (has_mass(arm.link0)) {
    tau += point_jacobians(arm, pose, q, 0, arm_link_com(arm, pose, 0)).linear.transpose() * (arm.link0.mass * g);
  }
  return tau;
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
