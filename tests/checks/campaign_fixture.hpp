#pragma once
// The campaign tests' grid: 8 runs of the fake session (regime x payload x seed) and a row lookup.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../cli/run_command.hpp"

namespace zimp::test {

// A base scenario in sim/'s schema beside the campaign file, naming a config by a relative path.
inline std::string write_campaign(const std::string& dir, const std::string& extra = "") {
  std::filesystem::create_directories(dir + "/scenarios");
  test::write_file(dir + "/robot.yaml", "robot: {}\n");
  test::write_file(dir + "/scenarios/base.yaml",
                   "scenario:\n  name: base\n  robot: ../robot.yaml\n  payload: 2.0\n  regime: cd\n  duration: 10\n"
                   "  noise: {seed: 0}\nchecks: {window_start_s: 0}\n");
  test::write_file(dir + "/c.yaml", "campaign:\n  name: test\n  base_scenario: scenarios/base.yaml\n"
                                    "  set: {scenario.duration: 1.5}\n"
                                    "  axes:\n"
                                    "    - {name: regime, key: scenario.regime, values: [ud, cd]}\n"
                                    "    - {name: payload, key: scenario.payload, values: [2, 5]}\n"
                                    "    - {name: seed, key: scenario.noise.seed, values: [1, 2]}\n"
                                    "  violin: {x: regime, panels: [payload]}\n" +
                                        extra);
  return dir + "/c.yaml";
}

inline nlohmann::json row(const nlohmann::json& agg, const std::string& regime, const std::string& payload) {
  for (const auto& r : agg["rows"]) {
    if (r["regime"] == regime && r["payload"] == payload) return r;
  }
  ADD_FAILURE() << "no row " << regime << " " << payload;
  return {};
}

}  // namespace zimp::test
