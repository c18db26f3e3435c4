#pragma once
// The Zero Moment Point extended with an external force (paper eqs. 1-4, 13-14).
//
// Sign convention (reference/aliengo.md): f_ext is the force acting ON the system at p_ext, in
// the world frame. The paper's eq. (4) takes the force the robot exerts instead and prints the
// acceleration term with a plus sign; here everything follows from the moment balance, which the
// simulator's centre of pressure confirms (tests in sim/). Angular momentum change is neglected.
//
// "The system" is whatever mass and CoM are passed in; f_ext is every other force on it besides
// gravity and the ground. Two common choices:
//   - robot + arm + payload together (total mass), f_ext = the outside disturbance only;
//   - robot + arm, with the payload's weight and inertia entering through f_ext at the end-effector.

#include "zimp/core/types.hpp"

namespace zimp {

struct ExternalForce {
  Vec3 force = Vec3::Zero();  // on the system, world frame, N
  Vec3 point = Vec3::Zero();  // where it acts, world frame, m
};

struct ZmpInput {
  double mass = 0.0;              // kg
  Vec3 com = Vec3::Zero();        // world, m
  Vec3 com_acc = Vec3::Zero();    // world, m/s^2
  ExternalForce external;
};

// General form (eq. 1-3 corrected for orientation): the point on the plane through
// `plane_point` with unit normal `normal` where the ground's moment has no tangential part:
// p = o + (n x tau_o) / (n . f), with f = m (g - a) + f_ext, tau_o = (c - o) x m (g - a) + (p_ext - o) x f_ext.
// Returns NaN components when the normal force vanishes (the feet are unloaded).
Vec3 zmp_general(const ZmpInput& in, const Vec3& plane_point, const Vec3& normal);

// Planar form on the horizontal ground z = ground_height (eq. 4 in this project's convention):
// x = [m (g + zdd) x - m z xdd + z_e f_x - x_e f_z] / [m (g + zdd) - f_z], heights above ground.
Vec2 zmp_planar(const ZmpInput& in, double ground_height = 0.0);

// Reduced passive-interface form along one horizontal axis (eq. 13): the robot (mass m_r, CoM
// x_c at height z_c, acceleration xdd_c) carries a load at x_l, z_l held by an equivalent spring-damper
// (k, c) about x_l0; the load's weight is transmitted statically. Axis values are relative to the
// ground point below the frame origin.
struct PassiveInterfaceState {
  double robot_mass = 0.0;
  double robot_com = 0.0;
  double robot_com_height = 0.0;
  double robot_com_acc = 0.0;
  double load_mass = 0.0;
  double load_position = 0.0;
  double load_rest_position = 0.0;
  double load_height = 0.0;
  double load_velocity = 0.0;
  double stiffness = 0.0;
  double damping = 0.0;
};
// x_zmp = (Phi + Delta) / (m_tot g), Phi = m_l g x_l + z_l (k (x_l - x_l0) + c xd_l),
// Delta = m_r g x_c - z_c m_r xdd_c   (minus: f_ext acts on the robot, see above).
double zmp_passive_interface(const PassiveInterfaceState& s);

// Incremental form (eq. 14): ZMP displacement from a load displacement dx and velocity dxd about
// the nominal configuration, CoM terms held constant.
double zmp_passive_interface_increment(double load_mass, double total_mass, double load_height, double stiffness,
                                       double damping, double dx, double dxd);

}  // namespace zimp
