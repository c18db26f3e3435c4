#pragma once
// The MJCF of the Aliengo with the passive arm and payload, written from the configs (never a
// hand-edited copy): robot from RobotParams, arm geometry from ArmParams, springs, dampers and
// preload rest positions from the ArmSetup (core/arm_modes.hpp make_arm_setup).

#include <string>

#include "zimp/core/arm_modes.hpp"
#include "zimp/core/params.hpp"
#include "zimp/sim/terrain.hpp"

namespace zimp::sim {

// Everything the plant is built from (immutable once the model is compiled).
struct PlantConfig {
  RobotParams robot;
  ArmParams arm;
  ArmSetup arm_setup;           // payload, regime, springs (stiffness, damping, rest)
  TerrainSpec terrain;
  double timestep = 0.0;        // s, physics step: robot.control_period_s / substeps for a session
  int substeps = 1;             // physics steps per control tick
  double ground_friction = 0.8;
  bool fixed_base = false;      // trunk welded to the world (tf-validate)
};

// The plant of a robot carrying `payload_kg` on the arm in `regime`, on `terrain`: one physics
// step per tick of the robot's low level (robot.control_period_s). What sessions, tests and the
// benchmarks build.
PlantConfig make_plant_config(const RobotParams& robot, const ArmParams& arm, double payload_kg, ArmRegime regime,
                              const TerrainSpec& terrain = {});

// MJCF text. `height_field` names the MuJoCo hfield asset when the terrain is not flat; its data
// is filled after compiling (see plant.hpp).
std::string make_mjcf(const PlantConfig& config, const HeightMap& height_map);

// Base height that puts the feet of the standing pose on the ground at the origin.
double standing_base_height(const RobotParams& robot, double ground_height);

}  // namespace zimp::sim
