#pragma once
// Which robot, arm, payload and thresholds a check uses for a session: the session's own configs
// (ZIMP_SESSION carries them as text) first, then the command line, then datasets/configs.

#include <optional>
#include <string>
#include <vector>

#include "zimp/checks/thresholds.hpp"
#include "zimp/common/config_files.hpp"
#include "zimp/core/params.hpp"

namespace zimp::checks {

struct SessionParams {
  RobotParams robot;
  ArmParams arm;
  double payload_kg = 0.0;
  Thresholds thresholds;
  std::string scenario_text;  // empty when the thresholds are the defaults
};

// The scenario is the file named on the command line if any, else the session config named like
// the session's scenario (or holding a `checks:` section). A robot config is one with a top-level
// `robot:` mapping, an arm config one with `arm.mount`. The payload is the scenario's
// `payload_kg`, `payload` (number) or `payload.mass_kg`, else 0.
SessionParams resolve_session_params(const std::vector<ConfigFile>& session_configs, const std::string& scenario_name,
                                     const std::optional<std::string>& scenario_path, const std::string& config_dir);

// The payload named in a scenario's YAML text (0 when it names none).
double scenario_payload_kg(const std::string& yaml_text, const std::string& source);

}  // namespace zimp::checks
