#include "zimp/core/zmp.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace zimp {

Vec3 zmp_general(const ZmpInput& in, const Vec3& plane_point, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  const Vec3 gravity(0, 0, -kGravity);
  const Vec3 gravito_inertial = in.mass * (gravity - in.com_acc);
  const Vec3 f = gravito_inertial + in.external.force;
  const Vec3 tau = (in.com - plane_point).cross(gravito_inertial) + (in.external.point - plane_point).cross(in.external.force);
  const double normal_force = n.dot(f);
  if (std::abs(normal_force) < 1e-12) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  return plane_point + n.cross(tau) / normal_force;
}

Vec2 zmp_planar(const ZmpInput& in, double ground_height) {
  const double m = in.mass;
  const double z = in.com.z() - ground_height;
  const double ze = in.external.point.z() - ground_height;
  const Vec3& a = in.com_acc;
  const Vec3& f = in.external.force;
  const double den = m * (kGravity + a.z()) - f.z();
  if (std::abs(den) < 1e-12) return Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  const double x = (m * (kGravity + a.z()) * in.com.x() - m * z * a.x() + ze * f.x() - in.external.point.x() * f.z()) / den;
  const double y = (m * (kGravity + a.z()) * in.com.y() - m * z * a.y() + ze * f.y() - in.external.point.y() * f.z()) / den;
  return {x, y};
}

double zmp_passive_interface(const PassiveInterfaceState& s) {
  const double phi = s.load_mass * kGravity * s.load_position +
                     s.load_height * (s.stiffness * (s.load_position - s.load_rest_position) + s.damping * s.load_velocity);
  const double delta = s.robot_mass * kGravity * s.robot_com - s.robot_com_height * s.robot_mass * s.robot_com_acc;
  return (phi + delta) / ((s.robot_mass + s.load_mass) * kGravity);
}

double zmp_passive_interface_increment(double load_mass, double total_mass, double load_height, double stiffness,
                                       double damping, double dx, double dxd) {
  return (load_mass * kGravity * dx + load_height * (stiffness * dx + damping * dxd)) / (total_mass * kGravity);
}

}  // namespace zimp
