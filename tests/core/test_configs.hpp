#pragma once
// Stock configs from datasets/configs, read by the tests (core/ itself never touches files).
#include <fstream>
#include <sstream>
#include <string>

#include "zimp/core/config.hpp"

namespace zimp::test {

inline std::string stock_config_path(const std::string& name) { return std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name; }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline RobotParams stock_robot() { return parse_robot_config(read_file(stock_config_path("aliengo.yaml")), "aliengo.yaml"); }
// The stock arm is the lab's released arm (datasets/configs/arm.yaml): links written out, link 0
// with mass. The rod arm (arm_rods.yaml) is this project's first design, kept for the tests of the
// rod form and as a second, different arm.
inline ArmParams stock_arm() { return parse_arm_config(read_file(stock_config_path("arm.yaml")), "arm.yaml"); }
inline ArmParams rod_arm() { return parse_arm_config(read_file(stock_config_path("arm_rods.yaml")), "arm_rods.yaml"); }

}  // namespace zimp::test
