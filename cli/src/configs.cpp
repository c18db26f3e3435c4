#include "zimp/cli/configs.hpp"

#include "zimp/cli/verb.hpp"
#include "zimp/core/config.hpp"

namespace zimp::cli {
namespace {

template <typename Parse>
auto load(const std::string& path, Parse parse) {
  const std::string text = read_text_file(path);
  try {
    return parse(text, path);
  } catch (const ConfigError& e) {
    throw InputError(e.what());
  }
}

}  // namespace

RobotParams load_robot_config(const std::string& path) { return load(path, parse_robot_config); }
ArmParams load_arm_config(const std::string& path) { return load(path, parse_arm_config); }
GaitParams load_gait_config(const std::string& path) { return load(path, parse_gait_config); }

}  // namespace zimp::cli
