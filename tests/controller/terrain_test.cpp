// Footholds on the terrain of ZIMP_TERRAIN (an OctoMap), and a bad octree is refused, not fatal.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <sstream>

#include "controller_fixtures.hpp"
#include "zimp/controller/foothold_edges.hpp"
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

// The edge of step_terrain() is the side at x = 0.30 between its 0 m and 0.1 m columns.
TEST(FootholdEdges, DistanceIsToTheSideBetweenColumnsOfDifferentHeight) {
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value()) << error;
  EXPECT_NEAR(distance_to_edge(*map, Vec2(0.29, 0.1), 0.04, 0.1), 0.01, 1e-9);
  EXPECT_NEAR(distance_to_edge(*map, Vec2(0.35, -0.2), 0.04, 0.1), 0.05, 1e-9);
  EXPECT_DOUBLE_EQ(distance_to_edge(*map, Vec2(0.0, 0.0), 0.04, 0.1), 0.1);  // none within reach
  EXPECT_DOUBLE_EQ(distance_to_edge(*map, Vec2(0.29, 0.1), 0.2, 0.1), 0.1);   // the step is below 0.2 m
}

TEST(FootholdEdges, AFootholdOnAnEdgeMovesToTheNearestClearPoint) {
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value()) << error;
  const FootholdEdgeParams edges{0.04, 0.04, 0.1};
  // 5 mm onto the step: 4.5 cm further onto it is clear (a grid of 1 cm, half the map's cell);
  // 3.5 cm back is not.
  const Vec2 moved = foothold_off_edges(*map, Vec2(0.305, 0.1), edges);
  EXPECT_NEAR(moved.x(), 0.345, 1e-12);
  EXPECT_DOUBLE_EQ(moved.y(), 0.1);
  EXPECT_GE(distance_to_edge(*map, moved, 0.04, 0.1), 0.04);
  // A clearance of several cells (the map's are 2 cm): 7 cm from the edge is still too near.
  const Vec2 far = foothold_off_edges(*map, Vec2(0.37, 0.1), FootholdEdgeParams{0.08, 0.04, 0.1});
  EXPECT_NEAR(far.x(), 0.38, 1e-12);
  // Clear ones stay exactly where they are, and clearance 0 turns it off.
  EXPECT_EQ(foothold_off_edges(*map, Vec2(0.2, 0.1), edges), Vec2(0.2, 0.1));
  EXPECT_EQ(foothold_off_edges(*map, Vec2(0.305, 0.1), FootholdEdgeParams{}), Vec2(0.305, 0.1));
}

TEST(FootholdEdges, WithoutAClearPointTheFarthestCandidateIsTaken) {
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value()) << error;
  // A 3 cm search cannot leave the 4 cm band: the candidate farthest from the edge, 3 cm further
  // onto the step (3 cm back would be 2.9 cm from it).
  const Vec2 moved = foothold_off_edges(*map, Vec2(0.301, 0.1), FootholdEdgeParams{0.04, 0.04, 0.03});
  EXPECT_NEAR(moved.x(), 0.331, 1e-12);
  EXPECT_DOUBLE_EQ(moved.y(), 0.1);
}

// The stock config keeps footholds 0.04 m off edges: one planned onto the step's edge lands clear
// of it, at the step's height.
TEST(FootholdEdges, PlannedFootholdsKeepOffTheEdge) {
  const ControllerParams p = test::stock_controller();
  ASSERT_GT(p.swing.edges.clearance, 0.0);
  std::string error;
  const auto map = TerrainMap::from_message(step_terrain(), error);
  ASSERT_TRUE(map.has_value());
  const Vec2 v(0.1, 0);
  const Vec3 nominal = plan_foothold(p, Leg::FL, Vec3(0.2, 0, 0), 0.0, v, v, 0.0, nullptr);
  // The same foothold with the base moved so that it falls 1 cm short of the step.
  const Vec3 base(0.2 + 0.29 - nominal.x(), 0, 0);
  const Vec3 fl = plan_foothold(p, Leg::FL, base, 0.0, v, v, 0.0, &*map);
  EXPECT_GE(distance_to_edge(*map, fl.head<2>(), p.swing.edges.step, 1.0), p.swing.edges.clearance);
  EXPECT_LE((fl.head<2>() - Vec2(0.29, nominal.y())).norm(), p.swing.edges.search);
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
