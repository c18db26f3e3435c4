// Every YAML file the platform reads (robot, arm, gait, controller, scenario, thresholds,
// campaign) refuses an unknown key through the binary a user runs: exit 2, one line naming the
// file, the key and the nearest known key. A campaign's set: or axis key that names nothing in its
// base scenario is the same error.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_command.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";
const std::string kZimp = ZIMP_BINARY;
const std::string kSim = ZIMP_SIM_BINARY;
const std::string kController = ZIMP_CONTROLLER_BINARY;

int copies_made = 0;

// A copy of a stock config with `from` replaced by `to`.
std::string stock_with(const std::string& dir, const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(kConfigs + "/" + name);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from << " in " << name;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  // A folder of its own: a copied controller.yaml finds the stock robot, gaits and arm beside it.
  const std::string folder = dir + "/" + std::to_string(++copies_made);
  std::filesystem::create_directories(folder);
  for (const char* other : {"aliengo.yaml", "arm.yaml", "gait_back_diagonal_crawl_df07.yaml", "gait_back_diagonal_crawl_df08.yaml"}) {
    if (name != other) write_file(folder + "/" + other, slurp(kConfigs + "/" + other));
  }
  const std::string path = folder + "/" + name;
  write_file(path, text);
  return path;
}

std::string scenario_text(const std::string& arm, const std::string& extra) {
  return "scenario:\n  name: keys\n  robot: " + kConfigs + "/aliengo.yaml\n  arm: " + arm + "\n  controller: " + kConfigs +
         "/controller.yaml\n  payload: 2.5\n  regime: cd\n  duration: 1.0\n" + extra;
}

// Exit 2, nothing on stdout, one line on stderr holding `says`. `timeout` keeps a node that
// wrongly accepted its config from running on.
void expect_refused(const std::string& command, const std::string& says) {
  const CommandResult r = run_command("timeout 60 " + command);
  EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(says), std::string::npos) << "expected '" << says << "' in: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ConfigKeys, RobotArmGaitAndControllerFiles) {
  const std::string dir = scratch_dir("config_keys_files");
  const std::string controller = kConfigs + "/controller.yaml";
  expect_refused(kController + " --config " + controller + " --robot " + stock_with(dir, "aliengo.yaml", "    height: 0.35", "    heigth: 0.35"),
                 "aliengo.yaml: robot.standing.heigth: unknown key, did you mean height?");
  expect_refused(kController + " --config " + controller + " --gait " +
                     stock_with(dir, "gait_circular_crawl_df07.yaml", "swing_apex_m:", "swing_apex:"),
                 "gait_circular_crawl_df07.yaml: gait.swing_apex: unknown key, did you mean swing_apex_m?");
  expect_refused(kController + " --config " + stock_with(dir, "controller.yaml", "    update_every:", "    update_evry:"),
                 "controller.yaml: controller.mpc.update_evry: unknown key, did you mean update_every?");
  expect_refused(kController + " --config " + stock_with(dir, "controller.yaml", "  wrench_source:", "  wrench_sorce:"),
                 "controller.yaml: controller.wrench_sorce: unknown key, did you mean wrench_source?");
  const std::string arm = stock_with(dir, "arm.yaml", "link_radius:", "link_radious:");
  write_file(dir + "/s.yaml", scenario_text(arm, ""));
  expect_refused(kSim + " --config " + dir + "/s.yaml --describe", "arm.yaml: arm.link_radious: unknown key, did you mean link_radius?");
}

TEST(ConfigKeys, ScenarioAndThresholds) {
  const std::string dir = scratch_dir("config_keys_scenario");
  const std::string arm = kConfigs + "/arm.yaml";
  write_file(dir + "/regim.yaml", scenario_text(arm, "").replace(scenario_text(arm, "").find("  regime: cd"), 11, "  regim: cd"));
  expect_refused(kZimp + " session --scenario " + dir + "/regim.yaml --out " + dir + "/out --json",
                 "regim.yaml: scenario.regim: unknown key, did you mean regime?");
  write_file(dir + "/impulse.yaml", scenario_text(arm, "  disturbances:\n    - {type: impulse_train, start: 1, frequency: 2}\n"));
  expect_refused(kSim + " --config " + dir + "/impulse.yaml --describe",
                 "impulse.yaml: scenario.disturbances[0].frequency: unknown key (known here:");
  write_file(dir + "/noise.yaml", scenario_text(arm, "  noise: {seed: 1, gyroscope: 0.01}\n"));
  expect_refused(kSim + " --config " + dir + "/noise.yaml --describe", "noise.yaml: scenario.noise.gyroscope: unknown key");
  // The thresholds (checks/ reads the scenario's `checks:` section): through a campaign's runs.
  write_file(dir + "/c.yaml", "campaign:\n  name: t\n  base_scenario: " + kConfigs +
                                  "/scenarios/walk_2kg_cd.yaml\n  set: {checks: {window_strat_s: 1}}\n"
                                  "  axes:\n    - {name: regime, key: scenario.regime, values: [ud, cd]}\n");
  expect_refused(kZimp + " campaign " + dir + "/c.yaml --list",
                 "c.yaml (run regime-ud): checks.window_strat_s: unknown key, did you mean window_start_s?");
}

TEST(ConfigKeys, CampaignFileAndKeysThatNameNothingInTheBaseScenario) {
  const std::string dir = scratch_dir("config_keys_campaign");
  const std::string head = "campaign:\n  name: t\n  base_scenario: " + kConfigs + "/scenarios/walk_2kg_cd.yaml\n";
  const std::string axis = "  axes:\n    - {name: regime, key: scenario.regime, values: [ud, cd, od]}\n";
  write_file(dir + "/axis.yaml", head + "  axes:\n    - {name: regime, key: scenario.regim, values: [ud, cd, od]}\n");
  expect_refused(kZimp + " campaign " + dir + "/axis.yaml --list",
                 "axis.yaml: campaign.axes[0].key: 'scenario.regim' names nothing in the base scenario " + kConfigs +
                     "/scenarios/walk_2kg_cd.yaml, did you mean scenario.regime?");
  write_file(dir + "/set.yaml", head + "  set: {scenario.duraton: 5}\n" + axis);
  expect_refused(kZimp + " campaign " + dir + "/set.yaml --list",
                 "set.yaml: campaign.set.scenario.duraton: 'scenario.duraton' names nothing in the base scenario");
  write_file(dir + "/deep.yaml", head + "  set: {scenario.noise.sead: 2}\n" + axis);
  expect_refused(kZimp + " campaign " + dir + "/deep.yaml --list", "did you mean scenario.noise.seed?");
  write_file(dir + "/own.yaml", head + axis + "  groub_by: [regime]\n");
  expect_refused(kZimp + " campaign " + dir + "/own.yaml --list", "own.yaml: campaign.groub_by: unknown key, did you mean group_by?");
  write_file(dir + "/item.yaml", head + "  axes:\n    - {name: regime, key: scenario.regime, values: [ud, cd], lables: [u, c]}\n");
  expect_refused(kZimp + " campaign " + dir + "/item.yaml --list", "item.yaml: campaign.axes[0].lables: unknown key, did you mean labels?");
  // The shipped campaigns expand.
  for (const char* c : {"damping", "table1", "table1_demo", "gaits", "walking", "pull_release", "lab"}) {
    const CommandResult r = run_command(kZimp + " campaign " + std::string(ZIMP_SOURCE_DIR) + "/datasets/campaigns/" + c + ".yaml --list");
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
  }
}

}  // namespace
}  // namespace zimp::test
