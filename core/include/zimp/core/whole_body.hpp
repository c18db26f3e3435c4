#pragma once
// Whole-body quantities from a logged or simulated state: link frames of the legs, feet in the
// world, and the CoM of robot + arm + payload. One rule for mirroring the front-right leg's link
// parameters, used by the simulator's model, the checks and the controller alike.

#include "zimp/core/params.hpp"

namespace zimp {

enum class LegLink { Hip, Thigh, Calf };

// The link's parameters for this leg: the config gives the front-right leg; the CoM's y flips on
// left legs and the hip's CoM x flips on hind legs (as the Aliengo's own description does).
RigidLink mirrored_leg_link(const RobotParams& robot, Leg leg, LegLink link);

struct Frame {
  Vec3 origin = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();  // frame axes in the parent (base or world) frame
};

// Link frames in the base frame: hip at the hip joint rotated about x by q_hip; thigh at the
// thigh joint, further rotated about y by q_thigh; calf at the knee, rotated about y by q_calf.
Frame leg_link_frame(const RobotParams& robot, Leg leg, LegLink link, const Vec3& q);

// The generalised gravity force on one leg's joints (hip, thigh, calf; positive where gravity
// pushes the joint) for gravity `gravity_base` in the base frame (R' (0, 0, -g)): what a swing
// leg's feed-forward cancels so that its PD does not sag under the leg's own weight.
Vec3 leg_gravity_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& gravity_base);

// One leg's joint-space mass matrix on a fixed base (hip, thigh, calf): its three links' masses
// and principal inertias (in the link frames) and the motors' reflected rotor inertia
// (`robot.armature`) on the diagonal. What a swing leg's inertial feed-forward multiplies the
// desired joint acceleration by.
Mat3 leg_mass_matrix(const RobotParams& robot, Leg leg, const Vec3& q);

// The joint torque that moves one leg along q, qd, qdd on a fixed base without gravity:
// M(q) qdd + C(q, qd) qd (the velocity-product term from M's derivatives, the Christoffel
// symbols; M's derivatives by central differences of leg_mass_matrix, which is smooth in q).
Vec3 leg_inertial_torque(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& qd, const Vec3& qdd);

// Base pose in the world: position and unit quaternion (w, x, y, z), base to world.
struct BasePose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

// 12 leg joints in FR, FL, RR, RL order, (hip, thigh, calf) each.
using LegJoints = Eigen::Matrix<double, 12, 1>;

std::array<Vec3, kNumLegs> feet_in_world(const RobotParams& robot, const BasePose& base, const LegJoints& q);

struct MassPoint {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();  // world
};
// The whole system: trunk, 12 leg links, the arm's two rods and the payload at the end-effector.
MassPoint whole_body_com(const RobotParams& robot, const ArmParams& arm, double payload_kg, const BasePose& base,
                         const LegJoints& q_legs, const Vec3& q_arm);
// The arm's two rods and the payload at the end-effector, base frame (the arm's share of
// whole_body_com; the nominal MPC's fixed arm wrench is this weight at its static pose).
MassPoint arm_com_base(const ArmParams& arm, double payload_kg, const Vec3& q_arm);
// Robot only (trunk and legs), for models that take the arm and load as an external force.
MassPoint robot_com(const RobotParams& robot, const BasePose& base, const LegJoints& q_legs);

// Roll, pitch, yaw (Z-Y-X) of a base orientation, rad.
Vec3 roll_pitch_yaw(const Quat& q);

}  // namespace zimp
