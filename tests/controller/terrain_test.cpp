// Footholds on the terrain of ZIMP_TERRAIN (an OctoMap), and a bad octree is refused, not fatal.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <sstream>

#include "controller_fixtures.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/controller/swing.hpp"

namespace zimp::controller {
namespace {

// Flat ground at z = 0 for x < 0.3 and a 0.1 m step beyond, as columns of 2 cm voxels.
terrain_t step_terrain() {
  const double res = 0.02;
  octomap::OcTree tree(res);
  for (double x = -1 + res / 2; x < 1; x += res) {
    for (double y = -1 + res / 2; y < 1; y += res) {
      const double top = x > 0.3 ? 0.1 : 0.0;
      for (double z = top - res / 2; z >= -0.04; z -= res) tree.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
    }
  }
  std::stringstream out;
  tree.writeBinary(out);
  const std::string bytes = out.str();
  terrain_t t{};
  t.seq = 4;
  t.resolution = res;
  t.source = "test:step";
  t.octree.assign(bytes.begin(), bytes.end());
  t.n_bytes = static_cast<int32_t>(t.octree.size());
  return t;
}

TEST(Terrain, HeightIsTheTopOfTheColumn) {
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value()) << error;
  EXPECT_NEAR(*map->height_at(0.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(*map->height_at(0.5, -0.2), 0.1, 1e-6);
  EXPECT_FALSE(map->height_at(3.0, 0.0).has_value());
}

TEST(Terrain, FootholdLandsOnTheStep) {
  const ControllerParams p = test::stock_controller();
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value());
  const Vec2 v(0.1, 0);
  const Vec3 fl = plan_foothold(p, Leg::FL, Vec3(0.2, 0, 0), 0.0, v, v, 0.0, &*map);  // hip at x = 0.44
  EXPECT_NEAR(fl.z(), 0.1 + p.robot.foot_radius, 1e-6);
  const Vec3 rl = plan_foothold(p, Leg::RL, Vec3(0.2, 0, 0), 0.0, v, v, 0.0, &*map);  // x = -0.04: flat
  EXPECT_NEAR(rl.z(), p.robot.foot_radius, 1e-6);
  const Vec3 no_map = plan_foothold(p, Leg::FL, Vec3(0.2, 0, 0), 0.0, v, v, 0.02, nullptr);
  EXPECT_NEAR(no_map.z(), 0.02 + p.robot.foot_radius, 1e-9);
}

TEST(Terrain, UnreadableOctreeIsAnEventAndTheControllerCarriesOn) {
  const ControllerParams p = test::stock_controller();
  ControllerState state;
  IpoptMpcSolver solver;
  terrain_t bad{};
  bad.seq = 1;
  bad.octree = {1, 2, 3};
  bad.n_bytes = 3;
  aliengo_state_t s = test::standing_state(p.robot, 0, 1'000'000);
  ControllerInputs in;
  in.state = &s;
  in.terrain = &bad;
  const ControllerOutputs out = step(p, state, in, solver);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, "terrain_rejected");
  EXPECT_EQ(out.command.mode, int8_t{aliengo_command_t::MODE_STAND});
  EXPECT_FALSE(state.terrain.has_value());
  // A good map is taken and named in the command's inputs.
  const terrain_t good = step_terrain();
  s = test::standing_state(p.robot, 1, 1'002'000);
  in.terrain = &good;
  const ControllerOutputs next = step(p, state, in, solver);
  EXPECT_TRUE(state.terrain.has_value());
  bool named = false;
  for (const auto& r : next.command.inputs) named = named || (r.channel == "ZIMP_TERRAIN" && r.seq == 4);
  EXPECT_TRUE(named);
}

// A foothold beyond the leg's reach from the hip is pulled back along the line to the hip, keeping
// its height; one within reach is left alone.
TEST(Footholds, ClampToReachPullsAFarFootholdBackToTheReachCircle) {
  const Vec3 far(0.5, 0.1, 0.03);
  const Vec3 clamped = clamp_to_reach(far, Vec2(0.2, 0.1), 0.19);
  EXPECT_NEAR(clamped.x(), 0.39, 1e-12);
  EXPECT_NEAR(clamped.y(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(clamped.z(), 0.03);
  const Vec3 near(0.3, 0.0, 0.0);
  EXPECT_EQ(clamp_to_reach(near, Vec2(0.2, 0.1), 0.19), near);
}

}  // namespace
}  // namespace zimp::controller
