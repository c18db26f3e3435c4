#pragma once
// The walk the bridge's fault tests run: 2 kg, CD, the back-diagonal crawl (duty 0.8) at 0.1 m/s
// from 1 s, flat ground. Its robot file is the stock one with the height fall limit at 2 cm:
// lying down puts the trunk on the ground, which the stock 0.15 m limit calls a fall (and ends
// the sim); the tilt limit (40 degrees) stays. Also the base tilt the tests judge the landing by.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "zimp/common/files.hpp"

namespace zimp::test {

inline std::string write_walk_scenario(const std::string& dir, double duration, const std::string& timing) {
  const std::string configs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";
  std::filesystem::create_directories(dir);
  std::string robot = read_text_file(configs + "/aliengo.yaml");
  const std::size_t at = robot.find("min_base_height: 0.15");
  if (at == std::string::npos) throw std::runtime_error("aliengo.yaml: no min_base_height: 0.15");
  robot.replace(at, 21, "min_base_height: 0.02");
  std::ofstream(dir + "/robot.yaml") << robot;
  std::ofstream(dir + "/s.yaml") << "scenario:\n  name: bridge_walk\n  robot: robot.yaml\n  arm: " << configs
                                 << "/arm.yaml\n  controller: " << configs << "/controller.yaml\n  gait: " << configs
                                 << "/gait_back_diagonal_crawl_df08.yaml\n  payload: 2.0\n  regime: cd\n"
                                 << "  forward_speed: 0.1\n  walk_start: 1.0\n  terrain: {type: flat}\n  disturbances: []\n"
                                 << "  duration: " << duration << "\n  timing: " << timing << "\n  noise: {seed: 1}\n";
  return dir + "/s.yaml";
}

// The base z axis from vertical, rad, from a w, x, y, z quaternion.
inline double tilt_of(const double* q) {
  const double zz = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
  return std::acos(std::clamp(zz, -1.0, 1.0));
}

}  // namespace zimp::test
