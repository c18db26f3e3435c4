#pragma once
// The zimp-controller node without its transport: it keeps the latest message of each input
// channel, runs one step() per ALIENGO_STATE, times each MPC solve (the node's only clock, given to
// the next tick and recorded in ZIMP_PLAN.solve_time_s so that a replay reads it as data), and
// returns the outputs in the order the node publishes them (ALIENGO_COMMAND last: in lockstep it
// releases the sim). The LCM shell (node/main.cpp) and the in-process session run this.
//
// With mpc.apply_after_ticks d > 0 the solve runs beside the ticks: a tick that asks for a plan
// returns its command at once and the node solves it (on a thread of its own live,
// SolveExecution::Thread; in the asking tick in lockstep and replay, Inline); d ticks later it
// waits for that solve (if it is still running) and gives its solution to the step, which applies it.
// When a plan is applied is then a count of ticks, not a clock: live, lockstep and replay give
// the same bits.

#include <memory>
#include <optional>
#include <semaphore>
#include <string>
#include <thread>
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

// Where a plan solved beside the ticks (mpc.apply_after_ticks > 0) is solved: on the node's own
// thread (live: the tick that asks returns at once), or in the tick that asks (lockstep sessions
// and replay, where nothing runs meanwhile: a thread's hand-over only cost time). It is applied d
// ticks later either way, so the bits are the same.
enum class SolveExecution { Thread, Inline };

class ControllerNode {
 public:
  explicit ControllerNode(ControllerParams params, SolveClock clock = SolveClock::Wall,
                          SolveExecution execution = SolveExecution::Thread);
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
  SolveExecution execution_;
  ControllerState state_;
  std::unique_ptr<MpcSolver> solver_;  // the one mpc.solver names
  class TimedSolver;
  std::unique_ptr<TimedSolver> timed_;  // solver_ as step() sees it, each solve timed
  std::optional<arm_state_t> arm_;
  std::optional<wrench_t> wrench_;
  std::optional<teleop_t> teleop_;
  std::optional<terrain_t> terrain_;
  std::int64_t last_state_utime_ = 0;
  std::optional<double> last_solve_time_s_;  // of the solve in the previous tick

  // The solve beside the ticks (mpc.apply_after_ticks > 0), on one thread the node keeps (a thread
  // started for each solve cost more than the solve: 15.7x real time against 19.5x in lockstep).
  // Between `start` and the release of `done` the thread alone touches the solver and `job`'s
  // request, finished solve and elapsed time; the ticks meanwhile count `ticks_left` down.
  struct SolveJob {
    SolveRequest request;
    FinishedSolve finished;
    double elapsed_s = 0.0;
    std::optional<double> recorded_solve_time_s;  // replay: what the log recorded for it
    int ticks_left = 0;
  };
  void solve_job();  // solves job_.request into job_.finished, timed
  void solve_thread();
  void start_solve(SolveRequest request, std::optional<double> recorded_solve_time_s);
  void wait_for_solve();
  SolveJob job_;
  bool in_flight_ = false;
  bool stopping_ = false;
  std::binary_semaphore start_{0}, done_{0};
  std::thread worker_;  // started with the first solve beside the ticks
};

}  // namespace zimp::controller
