// `zimp analyze identify` on simulated walking sessions of each regime (core/README.md "Arm
// identification"): springs, dampers and payload within 0.1 % of what the session configured
// (the simulator's Euler step, its own rule), the encoders' velocity noise left out of the fit,
// and a log without the arm's encoders refused with the channel named.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "../cli/run_command.hpp"
#include "../core/test_configs.hpp"
#include "zimp/controller/node_config.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/";

// The stock walk (2.5 kg, 20 s) with the regime given, its relative paths made absolute; `noise`
// in place of its noise section.
std::string walk_scenario(const std::string& dir, const std::string& regime, const std::string& noise = "") {
  std::string text = read_file(kConfigs + "scenarios/walk_2kg_cd.yaml");
  text = std::regex_replace(text, std::regex(R"(\.\./)"), kConfigs);
  text = std::regex_replace(text, std::regex("regime: cd"), "regime: " + regime);
  text = std::regex_replace(text, std::regex("payload: 2.0"), "payload: 2.5");
  if (!noise.empty()) text = std::regex_replace(text, std::regex("noise: \\{seed: 1\\}"), "noise: " + noise);
  const std::string path = dir + "/walk_" + regime + ".yaml";
  write_file(path, text);
  return path;
}

// identify's JSON for a session of `scenario`.
nlohmann::json identify_session(const std::string& dir, const std::string& scenario) {
  const CommandResult s = run_command(std::string(ZIMP_BINARY) + " session --scenario " + scenario + " --out " + dir + "/out");
  EXPECT_EQ(s.exit_code, 0) << s.err;
  const CommandResult r = run_command(std::string(ZIMP_BINARY) + " analyze identify " + dir + "/out/session.lcmlog --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return nlohmann::json::parse(r.out);
}

void expect_within(const nlohmann::json& d, double percent, const std::string& what) {
  const nlohmann::json& e = d.at("error_percent");
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(std::abs(e.at("stiffness")[j].get<double>()), percent) << what << " joint " << j;
    EXPECT_LT(std::abs(e.at("damping")[j].get<double>()), percent) << what << " joint " << j;
  }
  EXPECT_LT(std::abs(e.at("payload_kg").get<double>()), percent) << what;
}

// Every figure within 0.1 % (measured: 0.042 % at most, UD's yaw damper; core/README.md).
TEST(AnalyzeIdentify, SpringsDampersAndPayloadOfEachRegimeWithinATenthOfAPercent) {
  for (const std::string regime : {"ud", "cd", "od"}) {
    const std::string dir = scratch_dir("identify_" + regime);
    const nlohmann::json d = identify_session(dir, walk_scenario(dir, regime));
    EXPECT_EQ(d.at("regime"), regime);
    EXPECT_EQ(d.at("step_rule"), "euler");  // the log holds SIM_TRUTH
    expect_within(d, 0.1, regime);
    EXPECT_NEAR(d.at("configured").at("payload_kg").get<double>(), 2.5, 1e-12);
  }
}

// The encoders' velocity noise does not bias the fit: the dampers' integrals and the plant's
// step take the joints' velocity from their positions (0.02 rad/s of noise: within 0.2 %,
// measured 0.11 %; with the encoders' velocities at the windows' ends, the rule before, the
// payload came out 97 % low).
TEST(AnalyzeIdentify, TheEncodersVelocityNoiseIsLeftOut) {
  const std::string dir = scratch_dir("identify_noisy");
  const nlohmann::json d = identify_session(dir, walk_scenario(dir, "ud", "{seed: 1, joint_velocity: 0.02}"));
  expect_within(d, 0.2, "ud, velocity noise 0.02 rad/s");
}

// --write-arm: the session's arm with the identified springs and dampers, which the ARMPC then
// predicts with (its static_arm.arm_config).
TEST(AnalyzeIdentify, TheWrittenArmConfigIsWhatTheArmpcPredictsWith) {
  const std::string dir = scratch_dir("identify_write_arm");
  const CommandResult s =
      run_command(std::string(ZIMP_BINARY) + " session --scenario " + walk_scenario(dir, "ud") + " --out " + dir + "/out");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::string arm_path = dir + "/arm_identified.yaml";
  const CommandResult r = run_command(std::string(ZIMP_BINARY) + " analyze identify " + dir + "/out/session.lcmlog --json --write-arm " + arm_path);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json id = nlohmann::json::parse(r.out).at("identified");
  const ArmParams written = parse_arm_config(read_file(arm_path), arm_path);
  ASSERT_EQ(written.spring_sets.size(), 1u);
  const ArmParams stock = stock_arm();
  EXPECT_EQ(written.nominal_ee, stock.nominal_ee);  // the session's geometry
  EXPECT_EQ(written.link1.inertia, stock.link1.inertia);

  std::string controller = read_file(kConfigs + "controller_armpc.yaml");
  controller = std::regex_replace(controller, std::regex("robot_config: aliengo.yaml"), "robot_config: " + kConfigs + "aliengo.yaml");
  controller = std::regex_replace(controller, std::regex("gait_config: gait_"), "gait_config: " + kConfigs + "gait_");
  controller = std::regex_replace(controller, std::regex("arm_config: arm.yaml"), "arm_config: " + arm_path);
  write_file(dir + "/controller_armpc.yaml", controller);
  const controller::ControllerParams p = controller::load_controller_params(dir + "/controller_armpc.yaml", "", "", 2.5, "cd");
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(p.armpc.springs.stiffness[j], id.at("stiffness")[j].get<double>(), 1e-12) << j;
    EXPECT_NEAR(p.armpc.springs.damping[j], id.at("damping")[j].get<double>(), 1e-12) << j;
  }
}

// --step-rule overrides the rule the log implies (SIM_TRUTH: euler); an unknown rule is refused
// with the option named.
TEST(AnalyzeIdentify, TheStepRuleCanBeChosen) {
  const std::string dir = scratch_dir("identify_step_rule");
  const CommandResult s = run_command(std::string(ZIMP_BINARY) + " session --scenario " + walk_scenario(dir, "cd") + " --out " + dir + "/out");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::string log = dir + "/out/session.lcmlog";
  const CommandResult held = run_command(std::string(ZIMP_BINARY) + " analyze identify " + log + " --step-rule held --json");
  ASSERT_EQ(held.exit_code, 0) << held.err;
  EXPECT_EQ(nlohmann::json::parse(held.out).at("step_rule"), "held");
  const CommandResult euler = run_command(std::string(ZIMP_BINARY) + " analyze identify " + log + " --json");
  ASSERT_EQ(euler.exit_code, 0) << euler.err;
  EXPECT_EQ(nlohmann::json::parse(euler.out).at("step_rule"), "euler");
  EXPECT_NE(nlohmann::json::parse(held.out).at("identified"), nlohmann::json::parse(euler.out).at("identified"));
  const CommandResult bad = run_command(std::string(ZIMP_BINARY) + " analyze identify " + log + " --step-rule trapezoid");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--step-rule"), std::string::npos) << bad.err;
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
