#pragma once
// Reading the parameter files named on the command line (core/ parses; this reads the file).

#include <string>

#include "zimp/core/params.hpp"

namespace zimp::cli {

RobotParams load_robot_config(const std::string& path);
ArmParams load_arm_config(const std::string& path);
GaitParams load_gait_config(const std::string& path);

}  // namespace zimp::cli
