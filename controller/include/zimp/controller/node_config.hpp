#pragma once
// Loading the controller's configuration files (the shell's job: core/ and step() do no I/O).

#include <string>

#include "zimp/controller/controller_params.hpp"

namespace zimp::controller {

// Reads the controller YAML and the robot and gait files it names (paths relative to its folder),
// unless robot_path / gait_path override them. Throws zimp::InputError (a file that cannot be read)
// or zimp::ConfigError (a bad field), each naming the file.
ControllerParams load_controller_params(const std::string& config_path, const std::string& robot_path = "",
                                        const std::string& gait_path = "");

}  // namespace zimp::controller
