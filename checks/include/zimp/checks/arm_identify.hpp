#pragma once
// `zimp analyze identify`: the arm's joint stiffness and damping and the payload mass from a
// session's encoders (ARM_STATE) and IMU (ALIENGO_STATE), by core's identify_arm, beside the
// values the session was configured with when its ZIMP_SESSION says.

#include <optional>
#include <string>

#include "zimp/core/arm_identification.hpp"
#include "zimp/core/arm_modes.hpp"

namespace zimp::checks {

struct ArmIdentifyOptions {
  std::string log_path;
  double window_s = 0.5;      // s, a Hann window's length (core/README.md: the noise's effect least near it)
  double start_s = 2.0;       // from the first ALIENGO_STATE: after a session's stand-up
  std::string config_dir;     // for configs the log does not carry (datasets/configs)
  // How the samples were made; nullopt: from the log (EulerStep when it holds SIM_TRUTH, the
  // simulator's plant; HeldBase otherwise, the robot).
  std::optional<StepRule> rule;
};

struct ArmIdentifyResult {
  std::optional<ArmIdentification> identified;  // nullopt: the log does not excite every unknown
  long samples = 0;                             // ALIENGO_STATE ticks with their ARM_STATE
  ArmParams arm;                                // the geometry used (the session's arm config)
  std::optional<ArmJointSprings> configured_springs;  // from the session's payload and regime
  std::optional<double> configured_payload_kg;
  std::string regime;                           // the session's, or empty
  StepRule rule = StepRule::HeldBase;           // the one used
};

// Throws InputError for a log it cannot read or one without ARM_STATE.
ArmIdentifyResult identify_arm_from_log(const ArmIdentifyOptions& options);

}  // namespace zimp::checks
