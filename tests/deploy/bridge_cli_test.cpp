// zimp-bridge as a user runs it with bad input: --help, a misspelt key in its config or in the
// supervisor config it names, a missing file, a bad scenario, a link this build does not have.
// Each is exit 2 with one line naming the file and the field; nothing is started.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../cli/run_command.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";
const std::string kBridge = std::string(ZIMP_BINARY_DIR) + "/deploy/zimp-bridge";

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n' ? 1 : 0;
  return n;
}

// A copy of bridge.yaml (naming copies of its configs) in `dir`, `name`'s text edited.
std::string configs_with(const std::string& dir, const std::string& name, const std::string& from, const std::string& to) {
  std::filesystem::create_directories(dir);
  for (const char* f : {"bridge.yaml", "aliengo.yaml", "estimator.yaml", "supervisor.yaml", "unitree_link.yaml"}) {
    std::string text = slurp(kConfigs + "/" + f);
    if (name == f) {
      const std::size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    }
    write_file(dir + "/" + f, text);
  }
  return dir + "/bridge.yaml";
}

TEST(BridgeCli, Help) {
  const CommandResult r = run_command(kBridge + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--link"), std::string::npos);
  EXPECT_NE(r.out.find("ZIMP_EVENT"), std::string::npos);
}

// What zimp live --dry-run asks before it would start a link: this build's links.
TEST(BridgeCli, DescribeLinksSaysWhetherTheUnitreeLinkIsBuilt) {
  const CommandResult r = run_command(kBridge + " --describe-links");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto links = j.at("links").get<std::vector<std::string>>();
  EXPECT_NE(std::find(links.begin(), links.end(), "sim"), links.end());
#ifdef ZIMP_HAVE_UNITREE_SDK
  EXPECT_TRUE(j.at("unitree_sdk").get<bool>());
  EXPECT_NE(std::find(links.begin(), links.end(), "unitree"), links.end());
#else
  EXPECT_FALSE(j.at("unitree_sdk").get<bool>());
  EXPECT_EQ(std::find(links.begin(), links.end(), "unitree"), links.end());
#endif
}

TEST(BridgeCli, BadInputIsOneLineAndExit2) {
  const std::string dir = scratch_dir("bridge_cli");
  const std::string scenario = kConfigs + "/scenarios/walk_2kg_cd.yaml";
  struct Case {
    std::string args, says;
  };
  const std::string misspelt_bridge = configs_with(dir + "/a", "bridge.yaml", "supervisor:", "supervisr:");
  const std::string misspelt_supervisor = configs_with(dir + "/b", "supervisor.yaml", "max_tilt_rad:", "max_tilt:");
  configs_with(dir + "/d", "unitree_link.yaml", "contact_force_n:", "contact_force:");
  const std::string misspelt_link = dir + "/d/unitree_link.yaml";
  const std::string negative = configs_with(dir + "/c", "supervisor.yaml", "command_timeout_s: 0.02", "command_timeout_s: -1");
  for (const Case& c : std::vector<Case>{
           {"--config " + misspelt_bridge + " --scenario " + scenario, "bridge.supervisr: unknown key, did you mean supervisor?"},
           {"--config " + misspelt_supervisor + " --scenario " + scenario, "supervisor.yaml: supervisor.max_tilt"},
           {"--config " + negative + " --scenario " + scenario, "supervisor.command_timeout_s"},
           {"--config " + dir + "/none.yaml --scenario " + scenario, "none.yaml: cannot read"},
           {"--config " + kConfigs + "/bridge.yaml", "--scenario FILE is required"},
           {"--config " + kConfigs + "/bridge.yaml --scenario " + dir + "/none.yaml", "none.yaml"},
           {"--config " + kConfigs + "/bridge.yaml --link unitree", "--link unitree: --unitree-config FILE is required"},
           {"--config " + kConfigs + "/bridge.yaml --link unitree --unitree-config " + kConfigs + "/unitree_link.yaml",
            "--link unitree: this build has no Unitree SDK"},
           {"--config " + kConfigs + "/bridge.yaml --link unitree --unitree-config " + misspelt_link,
            "unitree_link.contact_force: unknown key"},
           {"--config " + kConfigs + "/bridge.yaml --link can --scenario " + scenario, "--link 'can'"},
           {"--config " + kConfigs + "/bridge.yaml --replay " + dir + "/none.lcmlog", "none.lcmlog: cannot open"},
           {"--config " + kConfigs + "/bridge.yaml --replay " + std::string(ZIMP_SOURCE_DIR) + "/datasets/sessions/walk.lcmlog.zst",
            "no ZIMP_BRIDGE_TICK"},
           {"--config", "--config"},
           {"--link sim --scenario " + scenario, "--config is required"},
       }) {
    const CommandResult r = run_command(kBridge + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace zimp::test
