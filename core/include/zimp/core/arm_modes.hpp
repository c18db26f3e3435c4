#pragma once
// Modal analysis of the loaded passive arm about its nominal configuration (base held fixed),
// the equivalent Cartesian impedance it presents, and the regime it falls in.

#include <string>
#include <vector>

#include "zimp/core/params.hpp"

namespace zimp {

// Damping-ratio bands that name a regime (ours; the paper says UD, CD, OD without numbers). The
// paper's CD damping (2.7) gives the lab's arm zeta 1.39 with 2.5 kg and 1.42 with Table I's 2 kg,
// so CD reaches 1.5; every OD set-up is above 3.
inline constexpr double kUnderdampedBelow = 0.7;  // zeta < 0.7: UD
inline constexpr double kOverdampedAbove = 1.5;   // zeta > 1.5: OD; CD in between

enum class ModeDirection { Longitudinal, Lateral, Vertical };
const char* to_string(ModeDirection d);
const char* to_string(ArmRegime r);

struct ArmMode {
  double frequency_hz = 0.0;  // undamped natural frequency
  double damping_ratio = 0.0;  // modal (classical) damping ratio phi' C phi / (2 w phi' M phi)
  ModeDirection direction = ModeDirection::Longitudinal;  // largest end-effector motion
  Vec3 ee_shape = Vec3::Zero();  // end-effector displacement of the unit-norm mode shape
  Vec3 joint_shape = Vec3::Zero();
};

// The arm linearised about a configuration: M ddq + C dq + K_eff dq = J^T f.
struct ArmLinearization {
  Vec3 q = Vec3::Zero();
  Mat3 mass;
  Mat3 damping;
  Mat3 stiffness;  // springs minus the gravity gradient; not positive definite means collapse
  Mat3 ee_jacobian;
};

ArmLinearization linearize_arm(const ArmParams& arm, double payload_kg, const ArmJointSprings& springs, const Vec3& q);

// Modes sorted by frequency. Throws std::domain_error if the loaded arm has no stable
// equilibrium there (gravity beats the springs).
std::vector<ArmMode> arm_modes(const ArmLinearization& lin);

// The mode that dominates end-effector motion along `direction` (world x for the paper's
// sagittal analysis): the largest modal compliance (ee_shape . d)^2 / k_modal.
int dominant_mode_index(const std::vector<ArmMode>& modes, const ArmLinearization& lin, const Vec3& direction);

ArmRegime classify_regime(double damping_ratio);

// A one-degree-of-freedom equivalent of one mode, seen at the end-effector along `direction`:
// the mode shape scaled to unit end-effector displacement along it.
struct EquivalentImpedance {
  double mass = 0.0;       // kg
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N s/m
};
EquivalentImpedance equivalent_impedance(const ArmLinearization& lin, const ArmMode& mode, const Vec3& direction);

// Full Cartesian impedance at the end-effector: K_x = J^-T K_eff J^-1, C_x = J^-T C J^-1.
struct CartesianImpedance {
  Mat3 stiffness;
  Mat3 damping;
};
CartesianImpedance cartesian_impedance(const ArmLinearization& lin);

// Uniform joint damping c (the same on every joint, as the paper's c = {2.7, 2.7, 2.7}) that gives
// the mode along `direction` the damping ratio `target`. Bisection; the ratio grows with c.
double damping_for_ratio(const ArmParams& arm, double payload_kg, const ArmJointSprings& springs, const Vec3& q,
                         const Vec3& direction, double target);

// Everything about one arm set-up (payload, regime) at its nominal configuration.
struct ArmSetup {
  double payload_kg = 0.0;
  ArmRegime regime = ArmRegime::CD;
  Vec3 q_nominal = Vec3::Zero();
  ArmJointSprings springs;
};
// Picks the spring set covering the payload, the regime's dampers, and sets the preload.
// Throws std::invalid_argument naming what is missing.
ArmSetup make_arm_setup(const ArmParams& arm, double payload_kg, ArmRegime regime);

}  // namespace zimp
