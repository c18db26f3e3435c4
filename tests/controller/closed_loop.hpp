#pragma once
// The controller's step function closed around the MuJoCo plant, in one process (no LCM): the
// plant fills ALIENGO_STATE and SIM_TRUTH as the simulator node would, step() answers, the plant
// applies the command. For the walking tests and the `controller_walk` experiment command.

#include <string>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/mpc_problem.hpp"
#include "zimp/core/types.hpp"
#include "zimp/sim/disturbance.hpp"
#include "zimp/sim/terrain.hpp"

namespace zimp::test {

struct WalkRun {
  std::string gait_file = "gait_back_diagonal_crawl_df07.yaml";  // in datasets/configs
  double payload_kg = 2.0;
  ArmRegime regime = ArmRegime::CD;
  double speed = 0.1;         // m/s forward
  double lateral_speed = 0.0; // m/s to the left
  double yaw_rate = 0.0;      // rad/s, counter-clockwise
  double duration_s = 60.0;   // of walking, after `stand_s`
  double stand_s = 1.0;       // standing before the start command
  double trace_every_s = 0.0; // > 0: one line to stderr this often (debugging)
  sim::TerrainSpec terrain;   // the plant's ground; the controller gets it as ZIMP_TERRAIN, as from zimp-sim
  std::vector<sim::Disturbance> disturbances;  // at the end-effector, times from the start command
  const controller::MpcSolver* solver = nullptr;  // nullptr: the one the config's mpc.solver names
};

struct WalkResult {
  bool fell = false;
  double fell_at_s = 0.0;
  std::string safe_mode;      // the controller's safe-mode cause, if it entered one
  double walked_s = 0.0;
  double mean_forward_speed = 0.0;  // base x over the walk after the start ramp (2 s), m/s
  double mean_lateral_speed = 0.0;  // base y, the same way
  double mean_yaw_rate = 0.0;       // base yaw (unwrapped), the same way
  double min_base_height = 1e9, max_base_height = -1e9;  // above the ground, m
  double max_abs_roll_deg = 0.0, max_abs_pitch_deg = 0.0;
  double rms_roll_deg = 0.0, rms_pitch_deg = 0.0;
  double margin_violation_pct = 0.0;  // ticks with the measured CoP margin below 0.04 m
  double min_margin = 1e9, mean_margin = 0.0;
  int solves = 0, solve_failures = 0;
  double sim_wall_s = 0.0;
};

WalkResult run_walk(const controller::ControllerParams& params, const WalkRun& run);

}  // namespace zimp::test
