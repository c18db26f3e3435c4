#include "zimp/controller/node_config.hpp"

#include <filesystem>

#include "zimp/common/config_files.hpp"
#include "zimp/common/files.hpp"

namespace zimp::controller {

ControllerParams load_controller_params(const std::string& config_path, const std::string& robot_path,
                                        const std::string& gait_path, double payload_kg, const std::string& regime) {
  const std::string text = read_text_file(config_path);
  const std::filesystem::path dir = std::filesystem::path(config_path).parent_path();
  const ControllerConfigFiles files = parse_controller_config_files(text, config_path);
  const std::string robot_file = robot_path.empty() ? (dir / files.robot_config).string() : robot_path;
  const std::string gait_file = gait_path.empty() ? (dir / files.gait_config).string() : gait_path;
  const RobotParams robot = load_robot_config(robot_file);
  const GaitParams gait = load_gait_config(gait_file);
  const ArmParams arm = load_arm_config((dir / files.arm_config).string());
  return parse_controller_config(text, config_path, robot, gait, arm, payload_kg, regime);
}

ObserverParams load_observer_params(const std::string& config_path, const std::string& arm_path, double payload_kg,
                                    const std::string& regime) {
  const std::string text = read_text_file(config_path);
  const std::filesystem::path dir = std::filesystem::path(config_path).parent_path();
  const ObserverConfigFiles files = parse_observer_config_files(text, config_path);
  const std::string arm_file = arm_path.empty() ? (dir / files.arm_config).string() : arm_path;
  return parse_observer_config(text, config_path, load_arm_config(arm_file), payload_kg, regime);
}

}  // namespace zimp::controller
