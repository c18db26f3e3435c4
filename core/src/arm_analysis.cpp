#include "zimp/core/arm_analysis.hpp"

namespace zimp {

ArmAnalysis analyze_arm(const RobotParams& robot, const ArmParams& arm, const ArmSetup& setup) {
  ArmAnalysis a;
  a.setup = setup;
  a.linearization = linearize_arm(arm, setup.payload_kg, setup.springs, setup.q_nominal);
  a.modes = arm_modes(a.linearization);
  a.dominant_mode = dominant_mode_index(a.modes, a.linearization, kSagittalAxis);
  const ArmMode& dominant = a.modes[static_cast<std::size_t>(a.dominant_mode)];
  a.regime = classify_regime(dominant.damping_ratio);
  a.equivalent = equivalent_impedance(a.linearization, dominant, kSagittalAxis);
  a.cartesian = cartesian_impedance(a.linearization);
  a.reduced.load_mass = a.equivalent.mass;
  a.reduced.stiffness = a.equivalent.stiffness;
  a.reduced.damping = a.equivalent.damping;
  a.reduced.load_height = robot.standing_height + arm.nominal_ee.z();
  a.reduced.total_mass = robot.total_mass() + arm.mass() + setup.payload_kg;
  return a;
}

ArmAnalysis analyze_arm(const RobotParams& robot, const ArmParams& arm, double payload_kg, ArmRegime regime) {
  return analyze_arm(robot, arm, make_arm_setup(arm, payload_kg, regime));
}

}  // namespace zimp
