#pragma once
// Immutable parameters of the robot, the passive arm, the payload and the gait (the "model" in
// MuJoCo's model/data split). Filled from YAML by config.hpp, never hard-coded elsewhere: no
// field has a value of its own here (all zero), so no number in this header can disagree with
// the configs that are run (datasets/configs/).

#include <string>
#include <vector>

#include "zimp/core/types.hpp"

namespace zimp {

struct RigidLink {
  double mass = 0.0;            // kg
  Vec3 com = Vec3::Zero();      // in the link frame, m
  Vec3 inertia = Vec3::Zero();  // principal moments, kg m^2
};

// When the robot has fallen (fall.hpp): the one definition the plant, the controller and the
// checks use.
struct FallLimits {
  double min_base_height = 0.0;  // m of the base above the ground: lower is a fall
  double max_tilt_rad = 0.0;     // of the base z axis from vertical: more is a fall
};

struct RobotParams {
  std::string name;
  RigidLink trunk;
  std::array<Vec3, kNumLegs> hip_position{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // hip joint, base frame
  double thigh_offset = 0.0;  // |y| offset thigh joint from hip joint (+ left legs)
  double thigh_length = 0.0;
  double calf_length = 0.0;
  double foot_radius = 0.0;
  RigidLink hip, thigh, calf;          // front-right leg; mirrored_leg_link() for the others
  Vec3 joint_lower = Vec3::Zero();     // hip, thigh, calf
  Vec3 joint_upper = Vec3::Zero();
  Vec3 torque_limit = Vec3::Zero();
  Vec3 velocity_limit = Vec3::Zero();
  Vec3 armature = Vec3::Zero();
  Vec3 friction_loss = Vec3::Zero();
  Vec3 joint_damping = Vec3::Zero();
  double standing_height = 0.0;
  Vec3 standing_joints = Vec3::Zero();
  // The low level's tick: one ALIENGO_STATE and one ALIENGO_COMMAND each (2 ms, 500 Hz). The
  // plant's physics step and the sim's clock come from it.
  double control_period_s = 0.0;
  FallLimits fall;

  double total_mass() const { return trunk.mass + kNumLegs * (hip.mass + thigh.mass + calf.mass); }
};

// One spring set of the arm: a lab fits springs for a payload range and dampers per regime.
struct ArmSpringSet {
  double payload_min = 0.0;  // kg, inclusive
  double payload_max = 0.0;  // kg, exclusive
  Vec3 stiffness = Vec3::Zero();  // N m/rad per joint
  Vec3 damping_ud = Vec3::Zero();  // N m s/rad per joint
  Vec3 damping_cd = Vec3::Zero();
  Vec3 damping_od = Vec3::Zero();
};

// One rigid link of the arm, in its own frame (origin at the joint it turns about; at zero
// angles the frame is the base's): mass, centre of mass, inertia about the centre of mass.
struct ArmLink {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

// The passive 3-joint arm: joint 1 yaw (z) at `mount`, joint 2 pitch (y) at `pitch_offset` in
// link 0's frame, joint 3 pitch (y) at `elbow_offset` in link 1's, the end-effector (where forces
// are applied) at `ee_offset` and the payload's point mass at `payload_offset` in link 2's. Two
// config forms (core/README.md): uniform rods (`link1_length`, ..., this project's arm: both
// joints at the mount, a massless link 0) or the links written out (the lab's arm).
struct ArmParams {
  Vec3 mount = Vec3::Zero();  // joint 1, base frame
  Vec3 pitch_offset = Vec3::Zero();
  Vec3 elbow_offset = Vec3::Zero();
  Vec3 ee_offset = Vec3::Zero();
  Vec3 payload_offset = Vec3::Zero();
  ArmLink link0, link1, link2;  // turning with joints 1, 2 and 3
  double link_radius = 0.0;  // the collision capsules from joint to joint
  // Nominal carrying configuration: the end-effector position in the base frame; the joint
  // angles follow from the elbow-up inverse kinematics.
  Vec3 nominal_ee = Vec3::Zero();
  Vec3 joint_lower = Vec3::Zero();
  Vec3 joint_upper = Vec3::Zero();
  std::vector<ArmSpringSet> spring_sets;

  double mass() const { return link0.mass + link1.mass + link2.mass; }
};

// The spring-damper law tau_i = -k_i (q_i - q0_i) - c_i dq_i for one arm set-up.
struct ArmJointSprings {
  Vec3 stiffness = Vec3::Zero();
  Vec3 damping = Vec3::Zero();
  Vec3 rest = Vec3::Zero();  // q0, set by preload so that the nominal pose is the equilibrium
};

enum class GaitType { Stand, BackDiagonalCrawl, CircularCrawl };

struct GaitParams {
  GaitType type = GaitType::Stand;
  double step_frequency_hz = 0.0;
  double duty_factor = 0.0;
  double swing_apex_m = 0.0;
};

}  // namespace zimp
