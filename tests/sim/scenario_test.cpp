// Scenario files, disturbances and terrain: what a scenario asks for is what the plant gets, and
// bad input names the file and field.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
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

TerrainKind load_scenario_text_kind(const std::string& text) { return parse_scenario(text, "s.yaml", kConfigs).terrain.kind; }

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

TEST(Terrain, BlocksAreTiltedPlanesBetweenTheGroundAndTheirHeightFromTheSeed) {
  TerrainSpec spec;
  spec.kind = TerrainKind::Blocks;
  spec.seed = 1;
  spec.block_size = 0.3;
  spec.block_height = 0.1;
  spec.block_tilt_deg = 10.0;
  spec.flat_radius = 0.35;
  spec.half_size = 2.0;
  spec.cell = 0.02;
  const HeightMap a = make_height_map(spec), b = make_height_map(spec);
  EXPECT_EQ(a.heights, b.heights);
  spec.seed = 2;
  EXPECT_NE(make_height_map(spec).heights, a.heights);
  EXPECT_GE(a.min(), 0.0);
  EXPECT_LE(a.max(), 0.1 + 1e-12);
  EXPECT_GT(a.max(), 0.09);  // some block is nearly as high as allowed
  EXPECT_DOUBLE_EQ(a.height_at(0.0, 0.0), 0.0);  // flat where the robot stands up
  // Inside a block (away from its edges and outside the blend to the flat start), neighbouring
  // cells lie on one plane tilted by at most 10 degrees; across an edge the step can be anything.
  const double max_slope = std::tan(10.0 * M_PI / 180.0);
  int interior = 0, steps = 0;
  for (int r = 1; r + 1 < a.rows; ++r) {
    for (int c = 1; c + 1 < a.cols; ++c) {
      const auto at_x = [&](int col) { return -a.half_size + col * a.cell; };  // as make_height_map places them
      const auto at_y = [&](int row) { return -a.half_size + row * a.cell; };
      const double x = at_x(c), y = at_y(r);
      if (std::hypot(x, y) < 0.35 + 0.3 + 0.05) continue;
      const bool same_block = std::floor(at_x(c - 1) / 0.3) == std::floor(at_x(c + 1) / 0.3) &&
                              std::floor(at_y(r - 1) / 0.3) == std::floor(at_y(r + 1) / 0.3);
      const double h = a.at(r, c), hx = a.at(r, c + 1) - a.at(r, c - 1), hy = a.at(r + 1, c) - a.at(r - 1, c);
      const double slope = std::hypot(hx, hy) / (2 * a.cell);
      if (same_block && h > 1e-9 && h < 0.1 - 1e-9 && a.at(r, c + 1) > 1e-9 && a.at(r, c - 1) > 1e-9 &&
          a.at(r + 1, c) > 1e-9 && a.at(r - 1, c) > 1e-9 && a.at(r, c + 1) < 0.1 - 1e-9 && a.at(r, c - 1) < 0.1 - 1e-9 &&
          a.at(r + 1, c) < 0.1 - 1e-9 && a.at(r - 1, c) < 0.1 - 1e-9) {
        ++interior;
        EXPECT_LE(slope, max_slope + 1e-9) << "x " << x << " y " << y;
      }
      if (!same_block && slope > 0.5) ++steps;
    }
  }
  EXPECT_GT(interior, 1000);
  EXPECT_GT(steps, 100) << "the blocks are blocks: steps at their edges";
}

TEST(Terrain, BlocksKeysAreChecked) {
  const std::string blocks = "  terrain: {type: blocks, seed: 1, block_size: 0.3, block_height: 0.1, block_tilt_deg: 10";
  EXPECT_EQ(error_of(scenario_text(blocks + "}\n")), "");
  EXPECT_EQ(load_scenario_text_kind(scenario_text(blocks + ", flat_radius: 0.35}\n")), TerrainKind::Blocks);
  EXPECT_NE(error_of(scenario_text(blocks + ", amplitude: 0.1}\n")).find("amplitude"), std::string::npos);
  EXPECT_NE(error_of(scenario_text("  terrain: {type: blocks, seed: 1, block_size: 0.3, block_height: 0.1}\n")).find("block_tilt_deg"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text(blocks.substr(0, blocks.size() - 2) + "45}\n")).find("block_tilt_deg: must be below 45"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("  terrain: {type: blocks, seed: 1, block_size: 0.01, block_height: 0.1, block_tilt_deg: 5}\n"))
                .find("block_size: must be at least two cells"),
            std::string::npos);
}

}  // namespace
}  // namespace zimp::sim
