#include "zimp/core/config.hpp"

#include "zimp/core/arm_model.hpp"

#include <algorithm>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <numbers>

namespace zimp {
namespace {

RigidLink parse_link(const ConfigReader& r) {
  RigidLink l;
  l.mass = r.positive("mass");
  l.com = r.vec3("com");
  l.inertia = r.positive_vec3("inertia");
  return l;
}

}  // namespace

const char* to_string(GaitType g) {
  switch (g) {
    case GaitType::Stand: return "stand";
    case GaitType::BackDiagonalCrawl: return "back_diagonal_crawl";
    case GaitType::CircularCrawl: return "circular_crawl";
  }
  return "?";
}

ArmRegime parse_regime(const std::string& name, const std::string& source, const std::string& field) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "ud") return ArmRegime::UD;
  if (n == "cd") return ArmRegime::CD;
  if (n == "od") return ArmRegime::OD;
  throw ConfigError(source, field, "unknown regime '" + name + "' (expected ud, cd or od)");
}

GaitType parse_gait_type(const std::string& name, const std::string& source, const std::string& field) {
  for (GaitType g : {GaitType::Stand, GaitType::BackDiagonalCrawl, GaitType::CircularCrawl}) {
    if (name == to_string(g)) return g;
  }
  throw ConfigError(source, field, "unknown gait '" + name + "' (expected stand, back_diagonal_crawl or circular_crawl)");
}

RobotParams parse_robot_config(const std::string& yaml_text, const std::string& source) {
  const ConfigReader doc(yaml_text, source);
  const ConfigReader r = doc.child("robot");
  RobotParams p;
  p.name = r.text("name");
  p.trunk = parse_link(r.child("trunk"));
  const ConfigReader hips = r.child("hip_positions");
  for (int i = 0; i < kNumLegs; ++i) p.hip_position[static_cast<std::size_t>(i)] = hips.vec3(kLegNames[static_cast<std::size_t>(i)]);
  p.thigh_offset = r.positive("thigh_offset");
  p.thigh_length = r.positive("thigh_length");
  p.calf_length = r.positive("calf_length");
  p.foot_radius = r.positive("foot_radius");
  const ConfigReader links = r.child("links");
  p.hip = parse_link(links.child("hip"));
  p.thigh = parse_link(links.child("thigh"));
  p.calf = parse_link(links.child("calf"));
  const ConfigReader limits = r.child("joint_limits");
  p.joint_lower = limits.vec3("lower");
  p.joint_upper = limits.vec3("upper");
  for (int j = 0; j < 3; ++j) {
    if (!(p.joint_lower[j] < p.joint_upper[j])) limits.fail("upper[" + std::to_string(j) + "]", "must be above lower");
  }
  p.torque_limit = r.positive_vec3("torque_limits");
  p.velocity_limit = r.positive_vec3("velocity_limits");
  p.armature = r.non_negative_vec3("armature");
  p.friction_loss = r.non_negative_vec3("friction_loss");
  p.joint_damping = r.non_negative_vec3("joint_damping");
  const ConfigReader standing = r.child("standing");
  p.standing_height = standing.positive("height");
  p.standing_joints = standing.vec3("joints");
  p.control_period_s = r.positive("control_period_s");
  const ConfigReader fall = r.child("fall");
  p.fall.min_base_height = fall.positive("min_base_height");
  const double max_tilt_deg = fall.positive("max_tilt_deg");
  if (max_tilt_deg >= 90.0) fall.fail("max_tilt_deg", "must be below 90");
  p.fall.max_tilt_rad = max_tilt_deg * M_PI / 180.0;
  doc.reject_unknown_keys();
  return p;
}

namespace {

// This project's arm: two uniform rods along x, both joints at the mount, link 0 massless.
void parse_rod_arm(const ConfigReader& r, ArmParams& a) {
  const double l1 = r.positive("link1_length"), l2 = r.positive("link2_length");
  const double m1 = r.positive("link1_mass"), m2 = r.positive("link2_mass");
  a.link_radius = r.positive("link_radius");
  set_rod_links(a, l1, l2, m1, m2);
}

// An offset in the arm's pitch plane: the inverse kinematics needs every joint, the end-effector
// and the payload in the plane of link 0's x and z.
Vec3 planar_offset(const ConfigReader& r, const std::string& key) {
  const Vec3 v = r.vec3(key);
  if (v.y() != 0.0) r.fail(key, "must lie in the arm's pitch plane (y = 0)");
  return v;
}

// {mass, com, inertia[, inertia_axes_rpy_deg]}: `inertia` three principal moments (as a robot
// link's), their axes turned from the link frame's by roll, pitch, yaw in degrees (extrinsic x,
// then y, then z); or six numbers, the full matrix in the link frame [xx, yy, zz, xy, xz, yz]
// (MJCF's fullinertia order; what `arm_config_yaml` writes).
ArmLink parse_arm_link(const ConfigReader& r, bool massless_allowed) {
  ArmLink l;
  l.mass = massless_allowed ? r.non_negative("mass") : r.positive("mass");
  l.com = r.vec3("com");
  const std::vector<double> v = r.numbers("inertia");
  if (v.size() == 6) {
    l.inertia << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    if (r.has("inertia_axes_rpy_deg")) r.fail("inertia_axes_rpy_deg", "only with three principal moments in inertia");
    if (l.inertia.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff() < 0) r.fail("inertia", "must be positive semi-definite");
    return l;
  }
  const Vec3 principal = r.non_negative_vec3("inertia");
  Mat3 axes = Mat3::Identity();
  if (r.has("inertia_axes_rpy_deg")) {
    const Vec3 rpy = r.vec3("inertia_axes_rpy_deg") * (std::numbers::pi / 180.0);
    axes = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
               .toRotationMatrix();
  }
  const Mat3 turned = axes * principal.asDiagonal() * axes.transpose();
  l.inertia = 0.5 * (turned + turned.transpose());  // symmetric to the last bit, as it is written back
  return l;
}

void parse_link_arm(const ConfigReader& r, ArmParams& a) {
  a.link_radius = r.positive("link_radius");
  a.pitch_offset = planar_offset(r, "pitch_offset");
  a.elbow_offset = planar_offset(r, "elbow_offset");
  a.ee_offset = planar_offset(r, "ee_offset");
  a.payload_offset = planar_offset(r, "payload_offset");
  a.link0 = parse_arm_link(r.child("link0"), true);
  a.link1 = parse_arm_link(r.child("link1"), false);
  a.link2 = parse_arm_link(r.child("link2"), false);
  if (a.elbow_offset.norm() == 0.0) r.fail("elbow_offset", "must not be zero");
  if (a.ee_offset.norm() == 0.0) r.fail("ee_offset", "must not be zero");
}

}  // namespace

ArmParams parse_arm_config(const std::string& yaml_text, const std::string& source) {
  const ConfigReader doc(yaml_text, source);
  const ConfigReader r = doc.child("arm");
  ArmParams a;
  a.mount = r.vec3("mount");
  if (r.has("link1_length")) {
    parse_rod_arm(r, a);
  } else {
    parse_link_arm(r, a);
  }
  a.nominal_ee = r.vec3("nominal_ee");
  a.joint_lower = r.vec3("joint_lower");
  a.joint_upper = r.vec3("joint_upper");
  for (const ConfigReader& s : r.child("spring_sets").items()) {
    ArmSpringSet set;
    const std::vector<double> range = s.numbers("payload_range");
    if (range.size() != 2 || range[0] < 0 || !(range[1] > range[0])) s.fail("payload_range", "expected [min, max] with 0 <= min < max");
    set.payload_min = range[0];
    set.payload_max = range[1];
    set.stiffness = s.positive_vec3("stiffness");
    const ConfigReader damping = s.child("damping");
    set.damping_ud = damping.non_negative_vec3("ud");
    set.damping_cd = damping.non_negative_vec3("cd");
    set.damping_od = damping.non_negative_vec3("od");
    a.spring_sets.push_back(set);
  }
  if (a.spring_sets.empty()) r.fail("spring_sets", "needs at least one spring set");
  doc.reject_unknown_keys();
  return a;
}

GaitParams parse_gait_config(const std::string& yaml_text, const std::string& source) {
  const ConfigReader doc(yaml_text, source);
  const ConfigReader r = doc.child("gait");
  GaitParams g;
  g.type = parse_gait_type(r.text("type"), source, r.path("type"));
  g.step_frequency_hz = r.positive("step_frequency_hz");
  g.duty_factor = r.positive("duty_factor");
  if (g.duty_factor >= 1.0) r.fail("duty_factor", "must be below 1");
  g.swing_apex_m = r.positive("swing_apex_m");
  doc.reject_unknown_keys();
  return g;
}

std::string exact_number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

namespace {

std::string number_text(double v) { return exact_number_text(v); }

// Written piece by piece into a stream: GCC 12 mis-warns (-Wrestrict) on "[" + string chains.
std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s << "[" << number_text(v.x()) << ", " << number_text(v.y()) << ", " << number_text(v.z()) << "]";
  return s.str();
}

std::string link_text(const ArmLink& l) {
  const Mat3& i = l.inertia;
  std::ostringstream s;
  s << "{mass: " << number_text(l.mass) << ", com: " << vec_text(l.com) << ", inertia: [" << number_text(i(0, 0)) << ", "
    << number_text(i(1, 1)) << ", " << number_text(i(2, 2)) << ", " << number_text(i(0, 1)) << ", " << number_text(i(0, 2))
    << ", " << number_text(i(1, 2)) << "]}";
  return s.str();
}

}  // namespace

std::string arm_config_yaml(const ArmParams& a) {
  std::ostringstream y;
  y << "arm:\n"
    << "  mount: " << vec_text(a.mount) << "\n"
    << "  pitch_offset: " << vec_text(a.pitch_offset) << "\n"
    << "  elbow_offset: " << vec_text(a.elbow_offset) << "\n"
    << "  ee_offset: " << vec_text(a.ee_offset) << "\n"
    << "  payload_offset: " << vec_text(a.payload_offset) << "\n"
    << "  link0: " << link_text(a.link0) << "\n"
    << "  link1: " << link_text(a.link1) << "\n"
    << "  link2: " << link_text(a.link2) << "\n"
    << "  link_radius: " << number_text(a.link_radius) << "\n"
    << "  nominal_ee: " << vec_text(a.nominal_ee) << "\n"
    << "  joint_lower: " << vec_text(a.joint_lower) << "\n"
    << "  joint_upper: " << vec_text(a.joint_upper) << "\n"
    << "  spring_sets:\n";
  for (const ArmSpringSet& set : a.spring_sets) {
    y << "    - payload_range: [" << number_text(set.payload_min) << ", " << number_text(set.payload_max) << "]\n"
      << "      stiffness: " << vec_text(set.stiffness) << "\n"
      << "      damping:\n"
      << "        ud: " << vec_text(set.damping_ud) << "\n"
      << "        cd: " << vec_text(set.damping_cd) << "\n"
      << "        od: " << vec_text(set.damping_od) << "\n";
  }
  return y.str();
}

}  // namespace zimp
