#include "zimp/sim/model.hpp"

#include <cmath>
#include <sstream>

#include "zimp/core/config.hpp"
#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/whole_body.hpp"

namespace zimp::sim {
namespace {

// Numbers in the MJCF at full precision so the model is exactly the config.
std::string num(double v) { return exact_number_text(v); }
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// Collision classes: the ground collides with everything on the robot; robot geoms never
// collide with each other (contype 1 & conaffinity 0 on both sides).
constexpr const char* kRobotCollision = R"( contype="1" conaffinity="0")";
constexpr const char* kVisualOnly = R"( contype="0" conaffinity="0" group="1")";

void inertial(std::ostringstream& x, const RigidLink& link, const Vec3& com, const std::string& indent) {
  x << indent << "<inertial pos=\"" << vec(com) << "\" mass=\"" << num(link.mass) << "\" diaginertia=\""
    << vec(link.inertia) << "\"/>\n";
}

void joint(std::ostringstream& x, const std::string& name, const char* axis, const RobotParams& r, int j,
           const std::string& indent) {
  x << indent << "<joint name=\"" << name << "\" type=\"hinge\" axis=\"" << axis << "\" limited=\"true\" range=\""
    << num(r.joint_lower[j]) << " " << num(r.joint_upper[j]) << "\" armature=\"" << num(r.armature[j])
    << "\" damping=\"" << num(r.joint_damping[j]) << "\" frictionloss=\"" << num(r.friction_loss[j]) << "\"/>\n";
}

void leg(std::ostringstream& x, const RobotParams& r, Leg l) {
  const std::string n = kLegNames[static_cast<std::size_t>(l)];
  const double side = leg_side(l);
  x << "      <body name=\"" << n << "_hip\" pos=\"" << vec(r.hip_position[static_cast<std::size_t>(l)]) << "\">\n";
  joint(x, n + "_hip_joint", "1 0 0", r, 0, "        ");
  // One mirroring rule for the links of every leg (core/whole_body.hpp), as the checks use.
  const RigidLink hip = mirrored_leg_link(r, l, LegLink::Hip), thigh = mirrored_leg_link(r, l, LegLink::Thigh);
  const RigidLink calf = mirrored_leg_link(r, l, LegLink::Calf);
  inertial(x, hip, hip.com, "        ");
  x << "        <body name=\"" << n << "_thigh\" pos=\"0 " << num(side * r.thigh_offset) << " 0\">\n";
  joint(x, n + "_thigh_joint", "0 1 0", r, 1, "          ");
  inertial(x, thigh, thigh.com, "          ");
  x << "          <geom type=\"capsule\" size=\"0.02\" fromto=\"0 0 0 0 0 " << num(-r.thigh_length) << "\""
    << kVisualOnly << "/>\n";
  x << "          <body name=\"" << n << "_calf\" pos=\"0 0 " << num(-r.thigh_length) << "\">\n";
  joint(x, n + "_calf_joint", "0 1 0", r, 2, "            ");
  inertial(x, calf, calf.com, "            ");
  x << "            <geom type=\"capsule\" size=\"0.015\" fromto=\"0 0 0 0 0 " << num(-r.calf_length) << "\""
    << kVisualOnly << "/>\n";
  x << "            <geom name=\"" << n << "_foot\" type=\"sphere\" size=\"" << num(r.foot_radius) << "\" pos=\"0 0 "
    << num(-r.calf_length) << "\" condim=\"3\"" << kRobotCollision << "/>\n";
  x << "          </body>\n        </body>\n      </body>\n";
}

// A link's inertia (MJCF `fullinertia` unless its axes are the link frame's) and its collision
// capsule from its joint to the next joint or the end-effector.
void link_body(std::ostringstream& x, const ArmLink& l, const Vec3& to, double radius, const std::string& indent) {
  const Mat3& i = l.inertia;
  x << indent << "<inertial pos=\"" << vec(l.com) << "\" mass=\"" << num(l.mass) << "\"";
  if (i.isDiagonal(0.0)) {
    x << " diaginertia=\"" << num(i(0, 0)) << " " << num(i(1, 1)) << " " << num(i(2, 2)) << "\"/>\n";
  } else {
    x << " fullinertia=\"" << num(i(0, 0)) << " " << num(i(1, 1)) << " " << num(i(2, 2)) << " " << num(i(0, 1)) << " "
      << num(i(0, 2)) << " " << num(i(1, 2)) << "\"/>\n";
  }
  x << indent << "<geom type=\"capsule\" size=\"" << num(radius) << "\" fromto=\"0 0 0 " << vec(to) << "\""
    << kRobotCollision << "/>\n";
}

// Passive spring-damper joint: MuJoCo's joint stiffness acts about springref, which is the
// preload rest position q0 of tau = -k (q - q0) - c dq.
void arm_joint(std::ostringstream& x, const std::string& name, const char* axis, const ArmParams& a,
               const ArmJointSprings& s, int j, const std::string& indent) {
  x << indent << "<joint name=\"" << name << "\" type=\"hinge\" axis=\"" << axis << "\" limited=\"true\" range=\""
    << num(a.joint_lower[j]) << " " << num(a.joint_upper[j]) << "\" stiffness=\"" << num(s.stiffness[j])
    << "\" springref=\"" << num(s.rest[j]) << "\" damping=\"" << num(s.damping[j]) << "\"/>\n";
}

void arm(std::ostringstream& x, const ArmParams& a, const ArmSetup& setup) {
  // Both pitch joints and both yaw and pitch at one point for this project's arm (a massless
  // link 0): one body "arm_link1" holds joints 1 and 2. The lab's arm has link 0 as its own body.
  const bool separate_link0 = a.link0.mass > 0 || a.pitch_offset != Vec3::Zero();
  std::string in = "        ";
  if (separate_link0) {
    x << "      <body name=\"arm_link0\" pos=\"" << vec(a.mount) << "\">\n";
    arm_joint(x, "arm_yaw", "0 0 1", a, setup.springs, 0, in);
    if (a.link0.mass > 0) link_body(x, a.link0, a.pitch_offset, a.link_radius, in);
    x << in << "<body name=\"arm_link1\" pos=\"" << vec(a.pitch_offset) << "\">\n";
    in += "  ";
  } else {
    x << "      <body name=\"arm_link1\" pos=\"" << vec(a.mount) << "\">\n";
    arm_joint(x, "arm_yaw", "0 0 1", a, setup.springs, 0, in);
  }
  arm_joint(x, "arm_pitch", "0 1 0", a, setup.springs, 1, in);
  link_body(x, a.link1, a.elbow_offset, a.link_radius, in);
  x << in << "<body name=\"arm_link2\" pos=\"" << vec(a.elbow_offset) << "\">\n";
  const std::string in2 = in + "  ";
  arm_joint(x, "arm_elbow", "0 1 0", a, setup.springs, 2, in2);
  link_body(x, a.link2, a.ee_offset, a.link_radius, in2);
  x << in2 << "<site name=\"ee\" pos=\"" << vec(a.ee_offset) << "\" size=\"0.01\"/>\n";
  if (setup.payload_kg > 0.0) {
    // A point mass (its own body so its mass shows in subtree sums); the sphere is for collision
    // and looks only, its inertia is negligible on purpose.
    x << in2 << "<body name=\"payload\" pos=\"" << vec(a.payload_offset) << "\">\n"
      << in2 << "  <inertial pos=\"0 0 0\" mass=\"" << num(setup.payload_kg) << "\" diaginertia=\"1e-8 1e-8 1e-8\"/>\n"
      << in2 << "  <geom type=\"sphere\" size=\"0.04\" mass=\"0\"" << kRobotCollision << "/>\n"
      << in2 << "</body>\n";
  }
  x << in << "</body>\n";
  if (separate_link0) x << "        </body>\n";
  x << "      </body>\n";
}

}  // namespace

double standing_base_height(const RobotParams& robot, double ground_height) {
  const Vec3 foot = leg_foot_position(robot, Leg::FR, robot.standing_joints);
  return ground_height - foot.z() + robot.foot_radius;
}

PlantConfig make_plant_config(const RobotParams& robot, const ArmParams& arm, double payload_kg, ArmRegime regime,
                              const TerrainSpec& terrain) {
  PlantConfig c;
  c.robot = robot;
  c.arm = arm;
  c.arm_setup = make_arm_setup(arm, payload_kg, regime);
  c.terrain = terrain;
  c.substeps = 1;
  c.timestep = robot.control_period_s;
  return c;
}

std::string make_mjcf(const PlantConfig& c, const HeightMap& map) {
  const RobotParams& r = c.robot;
  std::ostringstream x;
  x << "<mujoco model=\"aliengo_passive_arm\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << num(c.timestep) << "\" gravity=\"0 0 " << num(-kGravity) << "\">\n"
    << (c.fixed_base ? "    <flag contact=\"disable\"/>\n" : "") << "  </option>\n"
    << "  <default><geom friction=\"" << num(c.ground_friction) << " 0.02 0.01\"/></default>\n";
  const bool rough = map.rows > 0;
  if (rough) {
    // size: x half, y half, elevation range, base thickness; data is filled after compiling.
    const double elevation = std::max(map.max() - map.min(), 1e-6);
    x << "  <asset><hfield name=\"terrain\" nrow=\"" << map.rows << "\" ncol=\"" << map.cols << "\" size=\""
      << num(map.half_size) << " " << num(map.half_size) << " " << num(elevation) << " 0.1\"/></asset>\n";
  }
  x << "  <worldbody>\n";
  if (rough) {
    x << "    <geom name=\"ground\" type=\"hfield\" hfield=\"terrain\" pos=\"0 0 " << num(map.min())
      << "\" contype=\"1\" conaffinity=\"1\" condim=\"3\"/>\n";
  } else {
    x << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"1\" conaffinity=\"1\" condim=\"3\"/>\n";
  }
  const double ground = rough ? map.height_at(0.0, 0.0) : 0.0;
  x << "    <body name=\"trunk\" pos=\"0 0 " << num(standing_base_height(r, ground)) << "\">\n";
  if (!c.fixed_base) x << "      <freejoint name=\"root\"/>\n";
  inertial(x, r.trunk, r.trunk.com, "      ");
  x << "      <geom name=\"trunk\" type=\"box\" size=\"0.18 0.075 0.056\"" << kRobotCollision << "/>\n"
    << "      <site name=\"imu\" pos=\"0 0 0\" size=\"0.01\"/>\n";
  for (int l = 0; l < kNumLegs; ++l) leg(x, r, static_cast<Leg>(l));
  arm(x, c.arm, c.arm_setup);
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  for (int l = 0; l < kNumLegs; ++l) {
    const std::string n = kLegNames[static_cast<std::size_t>(l)];
    const char* parts[3] = {"hip", "thigh", "calf"};
    for (int j = 0; j < 3; ++j) {
      x << "    <motor name=\"" << n << "_" << parts[j] << "\" joint=\"" << n << "_" << parts[j]
        << "_joint\" ctrllimited=\"true\" ctrlrange=\"" << num(-r.torque_limit[j]) << " " << num(r.torque_limit[j])
        << "\"/>\n";
    }
  }
  x << "  </actuator>\n  <sensor>\n"
    << "    <accelerometer name=\"imu_accel\" site=\"imu\"/>\n"
    << "    <gyro name=\"imu_gyro\" site=\"imu\"/>\n"
    << "  </sensor>\n</mujoco>\n";
  return x.str();
}

}  // namespace zimp::sim
