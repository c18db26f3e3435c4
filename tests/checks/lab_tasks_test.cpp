// The lab's task set (controller/README.md "The lab's tasks"): each lab_* scenario as shipped,
// through `zimp session` and `zimp check`, against the README's figures.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "../cli/run_command.hpp"
#include "../core/test_configs.hpp"

namespace zimp::test {
namespace {

const std::string kScenarios = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/scenarios/";

nlohmann::json run_session(const std::string& name, const std::string& dir) {
  const CommandResult r =
      run_command(std::string(ZIMP_BINARY) + " session --scenario " + kScenarios + name + ".yaml --out " + dir + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(LabTasks, RoughTerrainWalksOverTheBlocks) {
  const std::string dir = scratch_dir("lab_rough_terrain");
  const nlohmann::json s = run_session("lab_rough_terrain", dir + "/out");
  EXPECT_EQ(s.at("fell"), false);
  // README: 3.29 m travelled in the 40 s (0.1 m/s commanded for 34 s).
  EXPECT_NEAR(s.at("mean_forward_speed_mps").get<double>() * s.at("sim_time_s").get<double>(), 3.29, 0.05);
  // Every invariant holds now that footholds keep off the map's edges (before: the minimum
  // margin at -0.058 m, a foot that slid off a block's edge).
  const CommandResult c = run_command(std::string(ZIMP_BINARY) + " check " + dir + "/out/session.lcmlog --json");
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  const nlohmann::json v = nlohmann::json::parse(c.out);
  EXPECT_TRUE(v.at("metrics").at("fall_time_s").is_null());
  EXPECT_NEAR(v.at("metrics").at("violation_percent").get<double>(), 0.07, 0.05);
  EXPECT_NEAR(v.at("metrics").at("min_margin_m").get<double>(), 0.037, 0.005);
}

// Forward, turn in place, backward, stop: no fall, every invariant holds.
TEST(LabTasks, LocomotionWalksEverySegment) {
  const std::string dir = scratch_dir("lab_locomotion");
  const nlohmann::json s = run_session("lab_locomotion", dir + "/out");
  EXPECT_EQ(s.at("fell"), false);
  EXPECT_DOUBLE_EQ(s.at("sim_time_s").get<double>(), 34.0);
  const CommandResult c = run_command(std::string(ZIMP_BINARY) + " check " + dir + "/out/session.lcmlog --json");
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_NEAR(nlohmann::json::parse(c.out).at("metrics").at("violation_percent").get<double>(), 0.00, 0.05);
}

// The three disturbance tasks with the stock nominal: no fall, and the README's violation share.
TEST(LabTasks, DisturbanceTasksStandOrWalkThroughTheirDisturbances) {
  for (const auto& [name, violation_percent] :
       std::vector<std::pair<std::string, double>>{{"lab_disturbance_rejection", 0.25}, {"lab_disturbance_sinusoidal", 0.0}, {"lab_pull_release", 0.0}}) {
    const std::string dir = scratch_dir(name);
    const nlohmann::json s = run_session(name, dir + "/out");
    EXPECT_EQ(s.at("fell"), false) << name;
    const CommandResult c = run_command(std::string(ZIMP_BINARY) + " check " + dir + "/out/session.lcmlog --json");
    ASSERT_EQ(c.exit_code, 0) << name << ": " << c.out << c.err;
    EXPECT_NEAR(nlohmann::json::parse(c.out).at("metrics").at("violation_percent").get<double>(), violation_percent, 0.05) << name;
  }
}

// The paper's Fig. 6 standing with the ARMPC (controller/README.md "End-effector tracking"): no
// fall, and the README's tracking errors per axis (RMS from 2 s after the reference starts).
TEST(LabTasks, EndEffectorFollowsTheSineAndTheCircleStanding) {
  for (const auto& [name, rms] : std::vector<std::pair<std::string, std::array<double, 3>>>{
           {"lab_ee_sine", {0.0031, 0.0033, 0.0008}}, {"lab_ee_circle", {0.0032, 0.0017, 0.0040}}}) {
    const std::string dir = scratch_dir(name);
    const nlohmann::json s = run_session(name, dir + "/out");
    EXPECT_EQ(s.at("fell"), false) << name;
    const CommandResult c = run_command(std::string(ZIMP_BINARY) + " check " + dir + "/out/session.lcmlog --json");
    ASSERT_EQ(c.exit_code, 0) << name << ": " << c.out << c.err;
    const nlohmann::json e = nlohmann::json::parse(c.out).at("metrics").at("eef_rms_error_m");
    ASSERT_TRUE(e.is_array()) << name;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(e[i].get<double>(), rms[static_cast<std::size_t>(i)], 0.0005) << name << " axis " << i;
    // The report draws the tracking and the ARMPC's predicted arm joints against the measured.
    const CommandResult r = run_command(std::string(ZIMP_BINARY) + " check " + dir + "/out/session.lcmlog --report " + dir + "/report");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string page = read_file(dir + "/report/index.html");
    for (const char* figure : {"end_effector.png", "end_effector_path.png", "arm_prediction.png"}) {
      EXPECT_NE(page.find(figure), std::string::npos) << name << ": " << figure;
      EXPECT_TRUE(std::filesystem::exists(dir + "/report/" + figure)) << name << ": " << figure;
    }
  }
}

}  // namespace
}  // namespace zimp::test
