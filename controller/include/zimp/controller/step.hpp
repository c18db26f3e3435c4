#pragma once
// The zimp-controller as a pure step function (DESIGN.md "Nodes are deterministic functions of
// their inputs"): outputs = step(params, state, inputs, solver). All memory is in ControllerState,
// time comes only from message utimes, and every output names the messages it was computed from.
// The node shell (node/main.cpp) only subscribes, calls step on each ALIENGO_STATE, and publishes.

#include <optional>
#include <string>
#include <vector>

#include "zimp/arm_state_t.hpp"
#include "zimp/controller/armpc_model.hpp"
#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/safety.hpp"
#include "zimp/controller/terrain_map.hpp"
#include "zimp/controller/walk.hpp"
#include "zimp/event_t.hpp"
#include "zimp/gait_t.hpp"
#include "zimp/plan_t.hpp"
#include "zimp/teleop_t.hpp"
#include "zimp/wrench_t.hpp"

namespace zimp::controller {

class MpcSolver;

// A plan's problem for the solve beside the ticks (mpc.apply_after_ticks > 0), and its solution.
struct SolveRequest {
  int64_t plan_seq = -1;
  MpcProblem problem;
  WarmStart warm;
};
struct FinishedSolve {
  int64_t plan_seq = -1;  // the request's
  SolveResult result;
};

// The latest message of each channel when an ALIENGO_STATE arrives (nullptr: none yet).
struct ControllerInputs {
  const aliengo_state_t* state = nullptr;  // required: the tick
  const arm_state_t* arm = nullptr;
  const wrench_t* wrench = nullptr;
  const teleop_t* teleop = nullptr;
  const terrain_t* terrain = nullptr;
  // How long the last MPC solve took, measured by the shell, on the first tick after it (what
  // ZIMP_PLAN.solve_time_s recorded, so a replay gives the same). Checked against
  // safety.solve_deadline_s.
  std::optional<double> last_solve_time_s;
  // mpc.apply_after_ticks > 0: the solution of the plan asked for that many ticks ago, given at
  // exactly that tick (the shell waits for it there), so that when it is applied is no clock's.
  const FinishedSolve* finished_solve = nullptr;
};

enum class Mode { Stand, Walk, Hold, Damping };
const char* to_string(Mode m);

struct ControllerState {
  Mode mode = Mode::Stand;
  LastState last_state;
  int64_t first_utime = 0;  // of the first accepted state: t = 0 for the autostart
  bool started = false;
  Joints stand_from = Joints::Zero();  // measured pose at start: the stand ramp's origin
  double ground_height = 0.0;          // estimate from the stance feet, world z
  int64_t last_teleop_seq = -1;
  // The end-effector target of the latest ZIMP_TELEOP that asked for one, at ee_target_time s
  // (none: the last one did not): the ARMPC tracks it.
  std::optional<EndEffectorTarget> ee_target;
  double ee_target_time = 0.0;
  bool autostart_done = false;
  WalkState walk;
  std::optional<TerrainMap> terrain;  // from the last accepted ZIMP_TERRAIN
  input_ref_t terrain_ref;             // which one (channel empty: none)
  int64_t last_terrain_seq = -1;
  // Per-channel publish counters.
  int64_t command_seq = 0, plan_seq = 0, gait_seq = 0, event_seq = 0;
};

struct ControllerOutputs {
  aliengo_command_t command;
  std::optional<plan_t> plan;        // at each MPC update
  std::optional<gait_t> gait;        // when the contact set changes
  std::vector<event_t> events;
  bool solved = false;               // an MPC solve ran in this step (the shell times it)
  std::optional<SolveRequest> solve_request;  // mpc.apply_after_ticks > 0: a plan to solve beside the ticks
};

// One ALIENGO_STATE tick. Never throws on bad input and never returns a non-finite command.
ControllerOutputs step(const ControllerParams& params, ControllerState& state, const ControllerInputs& inputs,
                       const MpcSolver& solver);

}  // namespace zimp::controller
