// Scenario files, disturbances and terrain: what a scenario asks for is what the plant gets, and
// bad input names the file and field.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../core/test_configs.hpp"
#include "zimp/core/config.hpp"
#include "zimp/sim/disturbance.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/terrain.hpp"

namespace zimp::sim {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

std::string scenario_text(const std::string& extra, const std::string& arm = "arm.yaml") {
  return "scenario:\n  name: t\n  robot: aliengo.yaml\n  arm: " + arm +
         "\n  controller: controller.yaml\n  payload: 2.5\n  regime: cd\n  duration: 5\n" + extra;
}

std::string error_of(const std::string& text, const std::string& dir = kConfigs) {
  try {
    parse_scenario(text, "s.yaml", dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, StockScenariosLoad) {
  for (const auto& entry : std::filesystem::directory_iterator(kConfigs + "/scenarios")) {
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_FALSE(s.name.empty()) << entry.path();
    EXPECT_GT(s.duration, 0.0);
  }
  const Scenario impulse = load_scenario(kConfigs + "/scenarios/impulse_2kg_cd.yaml");
  ASSERT_EQ(impulse.disturbances.size(), 1u);
  EXPECT_EQ(impulse.disturbances[0].type, DisturbanceType::ImpulseTrain);
  EXPECT_EQ(impulse.disturbances[0].count, 8);
  EXPECT_DOUBLE_EQ(impulse.disturbances[0].amplitude, 30.0);
  EXPECT_DOUBLE_EQ(impulse.payload_kg, 2.0);
  EXPECT_EQ(impulse.plant_config().arm_setup.payload_kg, 2.0);
}

// The velocity schedule: each command at its start, START with its velocity, STOP for zero; the
// old forward_speed / walk_start is one command.
TEST(Scenario, CommandScheduleAsksEachVelocityAtItsStart) {
  const Scenario s = parse_scenario(scenario_text("  commands:\n    - {start: 2, velocity: [0.1, 0, 0]}\n"
                                                  "    - {start: 14, velocity: [0, 0, 0.2]}\n"
                                                  "    - {start: 22, velocity: [-0.1, 0, 0]}\n"
                                                  "    - {start: 30, velocity: [0, 0, 0]}\n"),
                                    "s.yaml", kConfigs);
  ASSERT_EQ(s.commands.size(), 4u);
  std::size_t next = 0;
  std::int64_t seq = 0;
  EXPECT_TRUE(scheduled_teleop(s.commands, next, 1.998, 1'998'000, seq).empty());
  auto first = scheduled_teleop(s.commands, next, 2.0, 2'000'000, seq);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].command, int8_t{teleop_t::COMMAND_START});
  EXPECT_DOUBLE_EQ(first[0].base_velocity[0], 0.1);
  EXPECT_EQ(first[0].utime, 2'000'000);
  EXPECT_EQ(first[0].seq, 0);
  EXPECT_TRUE(scheduled_teleop(s.commands, next, 2.002, 2'002'000, seq).empty());  // once
  auto turn = scheduled_teleop(s.commands, next, 14.0, 14'000'000, seq);
  ASSERT_EQ(turn.size(), 1u);
  EXPECT_EQ(turn[0].command, int8_t{teleop_t::COMMAND_START});
  EXPECT_DOUBLE_EQ(turn[0].base_velocity[0], 0.0);
  EXPECT_DOUBLE_EQ(turn[0].base_velocity[2], 0.2);
  // A late caller gets everything due, in order.
  auto rest = scheduled_teleop(s.commands, next, 31.0, 31'000'000, seq);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_DOUBLE_EQ(rest[0].base_velocity[0], -0.1);
  EXPECT_EQ(rest[1].command, int8_t{teleop_t::COMMAND_STOP});
  EXPECT_EQ(rest[1].seq, 3);
  EXPECT_EQ(next, 4u);

  const Scenario old = parse_scenario(scenario_text("  forward_speed: 0.1\n  walk_start: 1.5\n"), "s.yaml", kConfigs);
  ASSERT_EQ(old.commands.size(), 1u);
  EXPECT_DOUBLE_EQ(old.commands[0].start, 1.5);
  EXPECT_EQ(old.commands[0].velocity, Vec3(0.1, 0, 0));
  EXPECT_TRUE(parse_scenario(scenario_text(""), "s.yaml", kConfigs).commands.empty());  // stand

  EXPECT_NE(error_of(scenario_text("  commands:\n    - {start: 5, velocity: [0.1, 0, 0]}\n    - {start: 2, velocity: [0, 0, 0]}\n"))
                .find("scenario.commands[1].start: commands must be in time order"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("  forward_speed: 0.1\n  commands:\n    - {start: 5, velocity: [0.1, 0, 0]}\n"))
                .find("scenario.commands: give either commands or forward_speed"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("  commands:\n    - {start: 5, speed: [0.1, 0, 0]}\n")).find("scenario.commands[0]"),
            std::string::npos);
}

TEST(Scenario, BadInputNamesTheField) {
  EXPECT_NE(error_of(scenario_text("  disturbances:\n    - {type: shove, start: 1}\n")).find("s.yaml: scenario.disturbances[0].type: unknown disturbance type 'shove'"),
            std::string::npos)
      << error_of(scenario_text("  disturbances:\n    - {type: shove, start: 1}\n"));
  EXPECT_NE(error_of(scenario_text("  terrain: {type: file, file: no_such_map.csv}\n")).find("scenario.terrain.file: cannot read"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("  timing: sometimes\n")).find("scenario.timing"), std::string::npos);
  EXPECT_NE(error_of(scenario_text("  disturbances:\n    - {type: sinusoid, start: 1}\n")).find("duration"), std::string::npos);

  // An arm with negative stiffness: the arm file's field is named.
  const std::string dir = testing::TempDir() + "/zimp_scenario_bad_arm";
  std::filesystem::create_directories(dir);
  std::string arm = test::read_file(kConfigs + "/arm.yaml");
  arm.replace(arm.find("stiffness: [5.0, 15.0, 5.0]"), 27, "stiffness: [5.0, -15.0, 5.0]");
  std::ofstream(dir + "/arm.yaml") << arm;
  for (const char* name : {"aliengo.yaml", "controller.yaml"}) {
    std::filesystem::copy_file(kConfigs + "/" + name, dir + "/" + name, std::filesystem::copy_options::overwrite_existing);
  }
  const std::string err = error_of(scenario_text(""), dir);
  EXPECT_NE(err.find("arm.yaml: arm.spring_sets[0].stiffness"), std::string::npos) << err;
}

TEST(Disturbance, PaperProfiles) {
  Disturbance impulse;  // 8 pulses of 30 N for 0.2 s
  impulse.amplitude = 30.0;
  impulse.start = 1.0;
  EXPECT_EQ(disturbance_force(impulse, 0.99), Vec3::Zero());
  EXPECT_EQ(disturbance_force(impulse, 1.1), Vec3(30, 0, 0));
  EXPECT_EQ(disturbance_force(impulse, 1.3), Vec3::Zero());
  EXPECT_EQ(disturbance_force(impulse, 1.0 + 7 * 2.0 + 0.1), Vec3(30, 0, 0));
  EXPECT_EQ(disturbance_force(impulse, 1.0 + 8 * 2.0 + 0.1), Vec3::Zero());
  EXPECT_EQ(disturbance_edges({impulse}).size(), 16u);

  Disturbance pull;
  pull.type = DisturbanceType::PullRelease;
  pull.amplitude = 20.0;
  pull.direction = Vec3::UnitY();
  EXPECT_NEAR(disturbance_force(pull, 0.5).y(), 10.0, 1e-12);
  EXPECT_NEAR(disturbance_force(pull, 3.9).y(), 20.0, 1e-12);
  EXPECT_EQ(disturbance_force(pull, 4.0), Vec3::Zero());  // released at once

  Disturbance sine;
  sine.type = DisturbanceType::Sinusoid;
  sine.amplitude = 20.0;
  EXPECT_NEAR(disturbance_force(sine, 0.25).x(), 20.0, 1e-9);
}

TEST(Terrain, SeedDecidesTheMapAndTheOctreeHoldsIt) {
  TerrainSpec spec;
  spec.kind = TerrainKind::Rough;
  spec.seed = 3;
  spec.amplitude = 0.03;
  spec.wavelength = 0.4;
  spec.half_size = 2.0;
  const HeightMap a = make_height_map(spec), b = make_height_map(spec);
  EXPECT_EQ(a.heights, b.heights);
  spec.seed = 4;
  EXPECT_NE(make_height_map(spec).heights, a.heights);
  EXPECT_LE(a.max(), 0.03 + 1e-12);
  EXPECT_GE(a.min(), -0.03 - 1e-12);
  EXPECT_GT(a.max() - a.min(), 0.02);
  EXPECT_DOUBLE_EQ(a.height_at(0.0, 0.0), 0.0);  // flat where the robot starts

  const std::vector<std::uint8_t> bytes = terrain_octree_bytes(a, 0.05, 2.0);
  std::stringstream in(std::string(bytes.begin(), bytes.end()));
  octomap::OcTree tree(0.05);
  ASSERT_TRUE(tree.readBinary(in));
  EXPECT_GT(tree.getNumLeafNodes(), 1000u);
  // A voxel just under the surface is occupied, one well above is not.
  const double x = 1.5, y = -1.2, h = a.height_at(x, y);
  octomap::OcTreeNode* below = tree.search(x, y, h - 0.03);
  ASSERT_NE(below, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(below));
  octomap::OcTreeNode* above = tree.search(x, y, h + 0.2);
  EXPECT_TRUE(above == nullptr || !tree.isNodeOccupied(above));
}

}  // namespace
}  // namespace zimp::sim
