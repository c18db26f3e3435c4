#pragma once
// One call that answers "what does this arm set-up do to the ZMP": the set-up at its nominal
// configuration, its modes, the dominant horizontal mode along world x (the paper's sagittal
// analysis), the equivalent impedance of that mode and the reduced model of G(s).

#include <vector>

#include "zimp/core/arm_modes.hpp"
#include "zimp/core/transfer_function.hpp"

namespace zimp {

struct ArmAnalysis {
  ArmSetup setup;
  ArmLinearization linearization;
  std::vector<ArmMode> modes;
  int dominant_mode = 0;
  ArmRegime regime = ArmRegime::CD;  // classified from the dominant mode's damping ratio
  EquivalentImpedance equivalent;
  CartesianImpedance cartesian;
  ReducedArmModel reduced;  // for G(s): load height from the standing base height
};

// Throws std::invalid_argument / std::domain_error (no spring set, unreachable pose, collapse).
ArmAnalysis analyze_arm(const RobotParams& robot, const ArmParams& arm, const ArmSetup& setup);
ArmAnalysis analyze_arm(const RobotParams& robot, const ArmParams& arm, double payload_kg, ArmRegime regime);

// Axis of the paper's analysis and of the disturbances: world (and base) x.
inline const Vec3 kSagittalAxis = Vec3::UnitX();

}  // namespace zimp
