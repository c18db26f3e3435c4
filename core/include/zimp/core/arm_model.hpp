#pragma once
// The passive 3-joint arm with its base held fixed, in the base frame (z up, gravity -z).
// Joint 1 yaw (z) at the mount, joint 2 pitch (y) at link 0's pitch offset, joint 3 pitch (y)
// at the elbow, link 2 to the end-effector; the payload is a point mass on link 2 (ArmParams).
// Positive pitch turns a link downwards (right-hand rule about +y).

#include <array>
#include <optional>

#include "zimp/core/params.hpp"

namespace zimp {

struct ArmPose {
  Vec3 pitch_joint;  // joint 2, base frame
  Vec3 elbow;        // joint 3
  Vec3 end_effector;
  Vec3 payload;
  Mat3 link0_rotation;  // link frame to base frame
  Mat3 link1_rotation;
  Mat3 link2_rotation;
};

// The centre of mass of link 0, 1 or 2 in the base frame.
Vec3 arm_link_com(const ArmParams& arm, const ArmPose& pose, int link);

// The arm as point masses: the links' centres of mass (link 0, 1, 2) and the payload, each with
// its base-frame position and linear Jacobian (the links' own rotational inertia left out).
struct ArmPoint {
  double mass = 0.0;
  Vec3 position = Vec3::Zero();
  Mat3 jacobian = Mat3::Zero();
};
std::array<ArmPoint, 4> arm_points(const ArmParams& arm, double payload_kg, const Vec3& q);

// The field the arm feels at its mount `r` in the base frame, from an IMU at the base origin that
// reads the specific force f = R' (a - g) and the rate w: gravity minus the mount's acceleration,
// -f - w x (w x r) (the angular-acceleration term is left out: a difference of gyro samples).
Vec3 arm_field_at_mount(const Vec3& specific_force, const Vec3& gyro, const Vec3& mount);

// This project's arm (the config's rod form): links 1 and 2 uniform rods of these lengths and
// masses (radius `arm.link_radius`) along x, both joints at the mount, link 0 massless, the
// payload at the end-effector.
void set_rod_links(ArmParams& arm, double link1_length, double link2_length, double link1_mass, double link2_mass);

ArmPose arm_forward_kinematics(const ArmParams& arm, const Vec3& q);
// Linear Jacobian of the end-effector (base frame).
Mat3 arm_ee_jacobian(const ArmParams& arm, const Vec3& q);
// The solution whose elbow angle (between the lines joint 2 to elbow and elbow to end-effector)
// is positive: elbow up for this project's arm, the zero pose's branch for the lab's. nullopt
// when out of reach.
std::optional<Vec3> arm_inverse_kinematics(const ArmParams& arm, const Vec3& end_effector);

// tau_i = -k_i (q_i - q0_i) - c_i dq_i
Vec3 arm_spring_damper_torque(const ArmJointSprings& springs, const Vec3& q, const Vec3& dq);

// Rigid-body terms of the arm with the payload (base fixed).
Mat3 arm_mass_matrix(const ArmParams& arm, double payload_kg, const Vec3& q);
// Generalised gravity force (positive where gravity pushes the joint): -dV/dq.
Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q);
// The links' rotational inertia about their centres of mass (base frame) as the moving base feels
// it, beyond what their point masses give: `total` = sum I_i, and `joint_map` = sum I_i J_w,i
// (J_w,i link i's angular velocity Jacobian), so that the links' angular momentum about their
// CoMs is total w + joint_map dq for a base turning at w. On a turning base the joints feel
// -joint_map' w' (the payload is a point: it has none).
struct ArmRotationalInertia {
  Mat3 total = Mat3::Zero();
  Mat3 joint_map = Mat3::Zero();
};
ArmRotationalInertia arm_rotational_inertia(const ArmParams& arm, const Vec3& q);
// The same for any uniform field in the base frame: on a base that accelerates by a (and does not
// turn), the arm moves as on a fixed base under gravity g - a.
Vec3 arm_gravity_torque(const ArmParams& arm, double payload_kg, const Vec3& q, const Vec3& gravity_base);
// The velocity-product term of the generalised momentum's rate, p = M(q) dq:
//   dp/dt = tau + gravity + arm_momentum_velocity_term(q, dq),  its i-th entry 0.5 dq' dM/dq_i dq
// (the Lagrangian's dL/dq_i), what a momentum observer integrates instead of C(q, dq) dq.
Vec3 arm_momentum_velocity_term(const ArmParams& arm, double payload_kg, const Vec3& q, const Vec3& dq);
// d(gravity torque)/dq: the gravity "stiffness" that adds to the springs' (with a minus sign).
Mat3 arm_gravity_torque_gradient(const ArmParams& arm, double payload_kg, const Vec3& q);

// Rest positions q0 that make q_nominal the static equilibrium with this payload:
// -K (q - q0) + tau_g(q) = 0  =>  q0 = q - K^-1 tau_g(q). This is the spring preload a lab sets.
Vec3 arm_rest_for_equilibrium(const ArmParams& arm, double payload_kg, const Vec3& stiffness, const Vec3& q_nominal);

// The nominal carrying configuration (elbow-up IK of arm.nominal_ee); nullopt if unreachable.
std::optional<Vec3> arm_nominal_configuration(const ArmParams& arm);

}  // namespace zimp
