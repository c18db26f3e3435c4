#include "zimp/core/arm_modes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "zimp/core/arm_model.hpp"

namespace zimp {

const char* to_string(ModeDirection d) {
  switch (d) {
    case ModeDirection::Longitudinal: return "longitudinal";
    case ModeDirection::Lateral: return "lateral";
    case ModeDirection::Vertical: return "vertical";
  }
  return "?";
}

const char* to_string(ArmRegime r) {
  switch (r) {
    case ArmRegime::UD: return "ud";
    case ArmRegime::CD: return "cd";
    case ArmRegime::OD: return "od";
  }
  return "?";
}

ArmLinearization linearize_arm(const ArmParams& arm, double payload_kg, const ArmJointSprings& springs, const Vec3& q) {
  ArmLinearization lin;
  lin.q = q;
  lin.mass = arm_mass_matrix(arm, payload_kg, q);
  lin.damping = springs.damping.asDiagonal();
  lin.stiffness = Mat3(springs.stiffness.asDiagonal()) - arm_gravity_torque_gradient(arm, payload_kg, q);
  lin.ee_jacobian = arm_ee_jacobian(arm, q);
  return lin;
}

std::vector<ArmMode> arm_modes(const ArmLinearization& lin) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> solver(lin.stiffness, lin.mass);
  if (solver.info() != Eigen::Success) throw std::domain_error("arm modal analysis failed");
  std::vector<ArmMode> modes;
  for (int i = 0; i < 3; ++i) {
    const double omega_sq = solver.eigenvalues()[i];
    if (!(omega_sq > 0.0)) {
      throw std::domain_error("the loaded arm has no stable equilibrium: gravity beats the springs (mode " +
                              std::to_string(i) + ")");
    }
    Vec3 phi = solver.eigenvectors().col(i).normalized();
    ArmMode m;
    const double omega = std::sqrt(omega_sq);
    m.frequency_hz = omega / (2.0 * M_PI);
    m.damping_ratio = phi.dot(lin.damping * phi) / (2.0 * omega * phi.dot(lin.mass * phi));
    m.ee_shape = lin.ee_jacobian * phi;
    int axis = 0;
    m.ee_shape.cwiseAbs().maxCoeff(&axis);
    if (m.ee_shape[axis] < 0) {  // a sign convention makes shapes comparable across runs
      phi = -phi;
      m.ee_shape = -m.ee_shape;
    }
    m.joint_shape = phi;
    m.direction = axis == 0 ? ModeDirection::Longitudinal : axis == 1 ? ModeDirection::Lateral : ModeDirection::Vertical;
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(), [](const ArmMode& a, const ArmMode& b) { return a.frequency_hz < b.frequency_hz; });
  return modes;
}

int dominant_mode_index(const std::vector<ArmMode>& modes, const ArmLinearization& lin, const Vec3& direction) {
  int best = -1;
  double best_compliance = 0.0;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Vec3& phi = modes[i].joint_shape;
    const double along = modes[i].ee_shape.dot(direction.normalized());
    const double compliance = along * along / phi.dot(lin.stiffness * phi);
    if (compliance > best_compliance) {
      best_compliance = compliance;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) throw std::domain_error("no arm mode moves the end-effector along the requested direction");
  return best;
}

ArmRegime classify_regime(double damping_ratio) {
  if (damping_ratio < kUnderdampedBelow) return ArmRegime::UD;
  if (damping_ratio > kOverdampedAbove) return ArmRegime::OD;
  return ArmRegime::CD;
}

EquivalentImpedance equivalent_impedance(const ArmLinearization& lin, const ArmMode& mode, const Vec3& direction) {
  const double along = mode.ee_shape.dot(direction.normalized());
  if (std::abs(along) < 1e-12) throw std::domain_error("mode does not move the end-effector along the direction");
  const Vec3 phi = mode.joint_shape / along;  // unit end-effector displacement along direction
  return {phi.dot(lin.mass * phi), phi.dot(lin.stiffness * phi), phi.dot(lin.damping * phi)};
}

CartesianImpedance cartesian_impedance(const ArmLinearization& lin) {
  const Mat3 j_inv = lin.ee_jacobian.inverse();
  return {j_inv.transpose() * lin.stiffness * j_inv, j_inv.transpose() * lin.damping * j_inv};
}

double damping_for_ratio(const ArmParams& arm, double payload_kg, const ArmJointSprings& springs, const Vec3& q,
                         const Vec3& direction, double target) {
  auto ratio_at = [&](double c) {
    ArmJointSprings s = springs;
    s.damping = Vec3::Constant(c);
    const ArmLinearization lin = linearize_arm(arm, payload_kg, s, q);
    const std::vector<ArmMode> modes = arm_modes(lin);
    return modes[static_cast<std::size_t>(dominant_mode_index(modes, lin, direction))].damping_ratio;
  };
  double lo = 0.0, hi = 1.0;
  while (ratio_at(hi) < target) {
    hi *= 2.0;
    if (hi > 1e6) throw std::domain_error("no damping reaches the requested ratio");
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio_at(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ArmSetup make_arm_setup(const ArmParams& arm, double payload_kg, ArmRegime regime) {
  const auto set = std::find_if(arm.spring_sets.begin(), arm.spring_sets.end(), [&](const ArmSpringSet& s) {
    return payload_kg >= s.payload_min && payload_kg < s.payload_max;
  });
  if (set == arm.spring_sets.end()) {
    throw std::invalid_argument("arm.spring_sets: no spring set covers a payload of " + std::to_string(payload_kg) + " kg");
  }
  const auto q = arm_nominal_configuration(arm);
  if (!q) throw std::invalid_argument("arm.nominal_ee: out of the arm's reach");
  ArmSetup setup;
  setup.payload_kg = payload_kg;
  setup.regime = regime;
  setup.q_nominal = *q;
  setup.springs.stiffness = set->stiffness;
  setup.springs.damping = regime == ArmRegime::UD ? set->damping_ud : regime == ArmRegime::CD ? set->damping_cd : set->damping_od;
  setup.springs.rest = arm_rest_for_equilibrium(arm, payload_kg, set->stiffness, *q);
  return setup;
}

}  // namespace zimp
