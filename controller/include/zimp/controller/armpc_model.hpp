#pragma once
// The ARMPC's prediction model (the paper's section V, its augmented dynamics): the single rigid
// body of srbd_mpc.hpp with the passive arm's three joints and their rates added to the state,
// 12 + 6 = 18, inputs still the twelve ground forces.
//
// The arm is four point masses (each link's at its CoM, the payload at its body; core's
// arm_points), l_i the lever from the robot's CoM (world, yaw of the node, small roll and pitch). With a_i = v' + w' x l_i + R J_i q'' each mass's
// acceleration, linearised at the measured joints q_bar (velocity products dropped):
//   linear:  m_t v' - sum m_i [l_i]x w' + R H' q''            = sum f + m_t g + f_e
//   angular: sum m_i [l_i]x v' + (I_w + sum m_i [l_i]x [l_i]x') w' + sum m_i [l_i]x R J_i q''
//                                       = sum (p_j - c) x f_j + sum l_i x m_i g + l_e x f_e
//   arm:     H R' v' - sum m_i J_i' R' [l_i]x w' + M_a q''      = -K (q - q0) - C q' + tau_g + J_e' R' f_e
// plus the links' own rotational inertia (core's arm_rotational_inertia: sum I_i w' + sum I_i J_w,i q''
// in the angular row, its transpose on w' in the arm's), with m_t the robot, arm and payload,
// H = sum m_i J_i' (so tau_g = H g), tau_g linearised in q
// and in the base's roll and pitch delta (gravity in the base frame g + g x delta: H [g]x delta),
// and f_e the estimated end-effector force (the observer's, or none). Its inverse mass matrix
// turns this into x' = A_c x + B_c u + c_c, discretised exactly for inputs held over a node
// (A_c is no longer nilpotent): [Phi Gamma] from exp([A_c I; 0 0] dt), B = Gamma B_c, c = Gamma c_c.
//
// Costs: the SRBD's on the base, plus the joints' deviation from their rest pose (the static
// equilibrium with this payload) and their rates. Rows: the SRBD's friction and ZMP rows, the
// ZMP's expected normal force the whole weight minus f_e,z.

#include <vector>

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/core/arm_model.hpp"

namespace zimp::controller {

inline constexpr int kArmpcStates = kSrbdStates + 6;

struct ArmJointState {
  Vec3 q = Vec3::Zero();
  Vec3 dq = Vec3::Zero();
};

// The arm as point masses at its links' centres of mass and the payload (in that order: link 0,
// 1, 2, payload; link 0 massless on this project's arm): masses, base-frame positions and
// Jacobians (exposed for tests: sum m_i J_i' g must be core's gravity torque).
inline constexpr std::size_t kArmMassPoints = 4;
inline constexpr std::size_t kPayloadPoint = 3;
struct ArmMassPoints {
  std::array<double, kArmMassPoints> mass{};
  std::array<Vec3, kArmMassPoints> position{};
  std::array<Mat3, kArmMassPoints> jacobian{};
};
ArmMassPoints arm_mass_points(const ArmParams& arm, double payload_kg, const Vec3& q);

// What the arm contributes at the joints q_bar, in the base frame: the same for every node of a
// problem (each node only turns it by its yaw), so computed once a problem.
struct ArmpcArmTerms {
  Vec3 q_bar = Vec3::Zero();
  ArmMassPoints points;
  Mat3 mass = Mat3::Zero();              // core's arm_mass_matrix
  ArmRotationalInertia links;            // the links' own rotational inertia
  Mat3 gravity_gradient = Mat3::Zero();  // d tau_g / dq
  Vec3 gravity_torque = Vec3::Zero();
  Mat3 ee_jacobian = Mat3::Zero();
  Vec3 end_effector = Vec3::Zero();
};
ArmpcArmTerms armpc_arm_terms(const ArmpcParams& arm, const Vec3& q_bar);

// The continuous model of one node, linearised at the joints q_bar (the terms', or computed).
ContinuousModel armpc_continuous_model(const MpcParams& mpc, const ArmpcParams& arm, const ArmpcArmTerms& terms,
                                       const SrbdStage& st, const Vec3& ee_force);
ContinuousModel armpc_continuous_model(const MpcParams& mpc, const ArmpcParams& arm, const SrbdStage& st, const Vec3& q_bar,
                                       const Vec3& ee_force);

// The ARMPC's problem from the measured base and arm, linearised at the measured joints.
MpcProblem build_armpc_problem(const MpcParams& mpc, const ArmpcParams& arm, const SrbdState& x0, const ArmJointState& arm0,
                               const std::vector<SrbdStage>& stages, const Vec3& ee_force);

// An end-effector target for the ARMPC's output cost: where the end-effector should be now
// (world) and how that moves (the look-ahead along the horizon).
struct EndEffectorTarget {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

// Adds to each node the cost w_ee (e(x_{k+1}) - r_k)^2 per world axis: e the end-effector's world
// position, linearised in the state (the CoM, the angles about the node's yaw and the joints at
// arm0.q: e = p + Rz (v + theta x v + J (q - q_bar)), v the end-effector from the CoM in the base
// frame), r_k the target moved on at its velocity for min(t_k, ee_lookahead_s) and held after;
// and the base's position and rpy weights replaced by the end-effector task's.
void add_end_effector_cost(MpcProblem& prob, const MpcParams& mpc, const ArmpcParams& arm, const ArmJointState& arm0,
                           const std::vector<SrbdStage>& stages, const EndEffectorTarget& target);


}  // namespace zimp::controller
