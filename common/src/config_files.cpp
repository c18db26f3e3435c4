#include "zimp/common/config_files.hpp"

#include "zimp/common/files.hpp"

namespace zimp {

ConfigFile read_config_file(const std::string& path) { return {path, read_text_file(path)}; }

ConfigReader open_config(const ConfigFile& file) { return ConfigReader(file.text, file.name); }

RobotParams load_robot_config(const std::string& path) { return parse_robot_config(read_text_file(path), path); }
ArmParams load_arm_config(const std::string& path) { return parse_arm_config(read_text_file(path), path); }
GaitParams load_gait_config(const std::string& path) { return parse_gait_config(read_text_file(path), path); }

}  // namespace zimp
