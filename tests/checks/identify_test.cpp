// `zimp analyze identify` on simulated walking sessions of each regime (core/README.md "Arm
// identification"): springs, dampers and payload within 10 % of what the session configured,
// and a log without the arm's encoders refused with the channel named.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "../cli/run_command.hpp"
#include "../core/test_configs.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/";

// The stock walk (2.5 kg, 20 s) with the regime given, its relative paths made absolute.
std::string walk_scenario(const std::string& dir, const std::string& regime) {
  std::string text = read_file(kConfigs + "scenarios/walk_2kg_cd.yaml");
  text = std::regex_replace(text, std::regex(R"(\.\./)"), kConfigs);
  text = std::regex_replace(text, std::regex("regime: cd"), "regime: " + regime);
  text = std::regex_replace(text, std::regex("payload: 2.0"), "payload: 2.5");
  const std::string path = dir + "/walk_" + regime + ".yaml";
  write_file(path, text);
  return path;
}

TEST(AnalyzeIdentify, SpringsDampersAndPayloadOfEachRegimeWithinTenPercent) {
  for (const std::string regime : {"ud", "cd", "od"}) {
    const std::string dir = scratch_dir("identify_" + regime);
    const CommandResult s =
        run_command(std::string(ZIMP_BINARY) + " session --scenario " + walk_scenario(dir, regime) + " --out " + dir + "/out");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const CommandResult r = run_command(std::string(ZIMP_BINARY) + " analyze identify " + dir + "/out/session.lcmlog --json");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const nlohmann::json d = nlohmann::json::parse(r.out);
    EXPECT_EQ(d.at("regime"), regime);
    const nlohmann::json& e = d.at("error_percent");
    for (int j = 0; j < 3; ++j) {
      EXPECT_LT(std::abs(e.at("stiffness")[j].get<double>()), 10.0) << regime << " joint " << j;
      EXPECT_LT(std::abs(e.at("damping")[j].get<double>()), 10.0) << regime << " joint " << j;
    }
    EXPECT_LT(std::abs(e.at("payload_kg").get<double>()), 10.0) << regime;
    EXPECT_NEAR(d.at("configured").at("payload_kg").get<double>(), 2.5, 1e-12);
  }
}

TEST(AnalyzeIdentify, ALogWithoutTheArmsEncodersNamesTheChannel) {
  const std::string dir = scratch_dir("identify_no_arm");
  const CommandResult s = run_command(std::string(ZIMP_BINARY) + " session --scenario " + walk_scenario(dir, "cd") +
                                      " --out " + dir + "/out");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const CommandResult f = run_command(std::string(ZIMP_BINARY) + " log filter " + dir + "/out/session.lcmlog " + dir +
                                      "/no_arm.lcmlog --channels ARM_STATE --invert");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const CommandResult r = run_command(std::string(ZIMP_BINARY) + " analyze identify " + dir + "/no_arm.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("channel ARM_STATE: no messages"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace zimp::test
