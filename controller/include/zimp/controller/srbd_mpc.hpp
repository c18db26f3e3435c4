#pragma once
// The nominal SRBD MPC of the paper's PACC baseline, built as an MpcProblem (mpc_problem.hpp).
//
// State (12): CoM position, roll-pitch-yaw, CoM linear velocity, angular velocity (all world).
// Input (12): ground reaction force on each foot (FR, FL, RR, RL; x, y, z, world); zero for swing feet.
// Dynamics, linearised about the reference yaw of each node with small roll and pitch (the usual
// convex-MPC model): p' = v, rpy' = Rz(yaw)^T w, m v' = sum f + f_d + m g,
// I_w w' = sum (p_foot - c_ref) x f + tau_d, with I_w = Rz I Rz^T. Discretised exactly for inputs
// held over each dt (the model is linear with a nilpotent A). The arm and payload are the fixed
// disturbance wrench (f_d, tau_d about the CoM), held over the whole horizon.
//
// ZMP rows: on flat ground the ZMP is the centre of pressure of the ground forces,
// p_zmp = sum fz_i p_i / sum fz_i. Keeping it m = zmp_margin + zmp_backoff (the plan's own
// back-off beyond the checked margin) inside edge e (point a, inward normal n):
//   sum_i fz_i (n . (p_i - a) - m) >= 0, linear in the forces. Divided by the expected total normal
// force Fz = m g - f_d,z so that the slack s (one per node) is in metres:
//   sum_i fz_i (n . (p_i - a) - m) / Fz + s >= 0.
// On a segment (two feet, duty 0.7) the ZMP is on the segment by construction; the rows keep it m
// from both ends (its lateral margin is zero, reported as such). One foot: no rows.

#include <array>
#include <vector>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/gait.hpp"
#include "zimp/controller/mpc_problem.hpp"
#include "zimp/core/support_polygon.hpp"

namespace zimp::controller {

inline constexpr int kSrbdStates = 12;
inline constexpr int kSrbdInputs = 12;
using Feet = std::array<Vec3, kNumLegs>;

struct SrbdState {
  Vec3 position = Vec3::Zero();  // CoM
  Vec3 rpy = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 omega = Vec3::Zero();  // world
  Eigen::VectorXd vector() const;
  static SrbdState from_vector(const Eigen::VectorXd& x);
};

// The wrench on the body besides gravity and the ground (world, torque about the CoM).
struct Disturbance {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

// What stage k needs: contacts and foot positions while u_k acts, and the reference for x_{k+1}.
struct SrbdStage {
  Contacts contact{true, true, true, true};
  Feet feet{};
  SrbdState reference;       // for x_{k+1}
  Vec3 com_linearisation = Vec3::Zero();  // CoM position the moment arms are taken from
};

// [v]x (so that [v]x w = v x w) and the rotation by `yaw` about z: the models' building blocks.
Mat3 skew(const Vec3& v);
Mat3 yaw_rotation(double yaw);

// One stage's continuous model x' = A_c x + B_c u + c_c (the ARMPC grows it by the arm).
struct ContinuousModel {
  Eigen::MatrixXd a, b;
  Eigen::VectorXd c;
};
ContinuousModel srbd_continuous_model(const MpcParams& mpc, const SrbdStage& st, const Disturbance& disturbance);

MpcProblem build_srbd_problem(const MpcParams& mpc, const SrbdState& x0, const std::vector<SrbdStage>& stages,
                              const Disturbance& disturbance);

// The pyramid inscribed in the friction cone of mpc.mu (|f_xy| <= mu fz): mu / sqrt(2) per axis,
// so that every force the MPC plans is inside the cone the checks verify.
double friction_pyramid_coefficient(const MpcParams& mpc);

// Per-foot bounds and friction rows of one stage (exposed for tests).
void srbd_force_bounds(const MpcParams& mpc, const Contacts& contact, Eigen::VectorXd& lower, Eigen::VectorXd& upper);
LinearRows srbd_friction_rows(const MpcParams& mpc, const Contacts& contact);
LinearRows srbd_zmp_rows(const MpcParams& mpc, const Contacts& contact, const Feet& feet, double normal_force);
double expected_normal_force(const MpcParams& mpc, const Disturbance& d);

// The centre of pressure of a force set (NaN when unloaded) and its margin in the contact polygon.
Vec2 center_of_pressure(const Eigen::VectorXd& u, const Contacts& contact, const Feet& feet);
double zmp_margin(const Vec2& zmp, const Contacts& contact, const Feet& feet);

}  // namespace zimp::controller
