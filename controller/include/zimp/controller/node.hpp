#pragma once
// The zimp-controller node without its transport: it keeps the latest message of each input
// channel, runs one step() per ALIENGO_STATE, times the MPC solve (the node's only clock, given to
// the next tick and recorded in ZIMP_PLAN.solve_time_s so that a replay reads it as data), and
// returns the outputs in the order the node publishes them (ALIENGO_COMMAND last: in lockstep it
// releases the sim). The LCM shell (node/main.cpp) and the in-process session run this.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "zimp/controller/step.hpp"

namespace zimp::controller {

class MpcSolver;

// One tick's messages, to be published in this order: events, gait, plan, command.
struct NodeOutputs {
  std::vector<event_t> events;
  std::optional<gait_t> gait;
  std::optional<plan_t> plan;
  aliengo_command_t command;
};

// The clock that times a tick: the wall (live and realtime: a solve the scheduler preempted is
// late), or the thread's CPU time (lockstep sessions, which wait for the node anyway: what the
// solve would take on this machine alone, not what the machine's other jobs made of it).
enum class SolveClock { Wall, ThreadCpu };

class ControllerNode {
 public:
  explicit ControllerNode(ControllerParams params, SolveClock clock = SolveClock::Wall);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  // The auxiliary inputs: the latest of each is what the next state's step sees.
  void on_arm(const arm_state_t& m) { arm_ = m; }
  void on_wrench(const wrench_t& m) { wrench_ = m; }
  void on_teleop(const teleop_t& m) { teleop_ = m; }
  void on_terrain(const terrain_t& m) { terrain_ = m; }

  // One tick. `recorded_solve_time_s` (replay): the solve time the log recorded for this tick's
  // plan, used instead of the clock, so the plan carries it and the next tick's deadline check
  // decides on it; a tick that solves without one (a changed config) is timed.
  NodeOutputs on_state(const aliengo_state_t& state, std::optional<double> recorded_solve_time_s = std::nullopt);

  // The ZIMP_EVENT that says a packet on `channel` was refused (not one intact message).
  event_t refused(const std::string& channel, std::size_t size);

  const ControllerParams& params() const { return params_; }
  const ControllerState& state() const { return state_; }

 private:
  ControllerParams params_;
  SolveClock clock_;
  ControllerState state_;
  std::unique_ptr<MpcSolver> solver_;  // the one mpc.solver names
  std::optional<arm_state_t> arm_;
  std::optional<wrench_t> wrench_;
  std::optional<teleop_t> teleop_;
  std::optional<terrain_t> terrain_;
  std::int64_t last_state_utime_ = 0;
  std::optional<double> last_solve_time_s_;  // of the solve in the previous tick
};

}  // namespace zimp::controller
