#pragma once
// Loading the controller's configuration files (the shell's job: core/ and step() do no I/O).

#include <string>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/observer.hpp"

namespace zimp::controller {

// Reads the controller YAML and the robot and gait files it names (paths relative to its folder),
// unless robot_path / gait_path override them; payload_kg >= 0 and a non-empty regime override
// the file's (a scenario's, as for the observer). Throws zimp::InputError (a file that cannot be
// read) or zimp::ConfigError (a bad field), each naming the file.
ControllerParams load_controller_params(const std::string& config_path, const std::string& robot_path = "",
                                        const std::string& gait_path = "", double payload_kg = -1.0,
                                        const std::string& regime = "");

// Reads the observer YAML and the arm file it names (relative to its folder) unless arm_path
// overrides it; payload_kg >= 0 and a non-empty regime override the file's (a scenario's).
ObserverParams load_observer_params(const std::string& config_path, const std::string& arm_path = "",
                                    double payload_kg = -1.0, const std::string& regime = "");

}  // namespace zimp::controller
