// The in-process execution of a lockstep `zimp session` (replay/session.hpp): the sim node's, the
// observer's (when the scenario names one) and the controller node's step functions
// (sim/sim_node.hpp, controller/observer.hpp, controller/node.hpp) called in one loop, every
// message handed to the recorder in the order the binaries publish it and each node given what it
// subscribes to. It lives here, at the top, because it is the one place
// that sees both the plant and the controller; replay/ owns the session and its record.

#include "zimp/cli/session_in_process.hpp"

#include <optional>
#include <stdexcept>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/observer.hpp"
#include "zimp/recorder/recorder.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

namespace zimp::cli {
namespace {

// Encodes into one reused buffer and records.
class Publisher {
 public:
  explicit Publisher(recorder::Recorder& rec) : rec_(rec) {}
  template <typename T>
  void operator()(const char* channel, const T& msg) {
    buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    rec_.record(channel, buffer_.data(), buffer_.size());
  }

 private:
  recorder::Recorder& rec_;
  std::vector<std::uint8_t> buffer_;
};

sim::SimNode make_sim_node(const sim::Scenario& scenario, const std::string& path) {
  try {
    return sim::SimNode(scenario);
  } catch (const std::runtime_error& e) {  // a model MuJoCo refuses is the scenario's fault
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace

std::string run_session_in_process(const replay::InProcessRun& run) {
  const sim::Scenario scenario = sim::load_scenario(run.scenario_path);
  const sim::SimNode node = make_sim_node(scenario, run.scenario_path);
  sim::SimNodeState sim_state = sim::make_node_state(node);
  // Lockstep: a solve is late by its own CPU time (controller/node.hpp SolveClock).
  controller::ControllerNode ctl(controller::load_controller_params(run.controller_config, run.robot_config, run.gait_config,
                                                                    run.payload_kg, run.regime),
                                 controller::SolveClock::ThreadCpu, controller::SolveExecution::Inline);
  std::optional<controller::ObserverNode> observer;
  if (!run.observer_config.empty()) {
    observer.emplace(controller::load_observer_params(run.observer_config, run.arm_config, run.payload_kg, run.regime));
  }
  Publisher publish(*run.recorder);

  // zimp-sim's order (its publish()): terrain, events, teleop, arm, truth, then the state.
  const auto sim_tick = [&](const sim::SimOutputs& out) {
    for (const terrain_t& t : out.terrain) {
      publish(channel::kTerrain, t);
      ctl.on_terrain(t);
    }
    for (const event_t& e : out.events) publish(channel::kEvent, e);
    for (const teleop_t& t : out.teleop) {
      publish(channel::kTeleop, t);
      ctl.on_teleop(t);
    }
    publish(channel::kArmState, out.arm);
    ctl.on_arm(out.arm);
    if (observer) observer->on_arm(out.arm);
    publish(channel::kSimTruth, out.truth);  // for the checks: the controller never reads it
    publish(channel::kAliengoState, out.state);
    return out.state;
  };
  // zimp-observer's order: events, then the wrench, all before the controller's tick (which in
  // lockstep waits for it: replay/session.cpp).
  const auto observer_tick = [&](const aliengo_state_t& state) {
    if (!observer) return;
    const controller::ObserverOutputs out = observer->on_state(state);
    for (const event_t& e : out.events) publish(channel::kEvent, e);
    if (out.wrench) {
      publish(channel::kWrench, *out.wrench);
      ctl.on_wrench(*out.wrench);
    }
  };
  // zimp-controller's order: events, gait, plan, then the command that releases the sim.
  const auto controller_tick = [&](const aliengo_state_t& state) {
    const controller::NodeOutputs out = ctl.on_state(state);
    for (const event_t& e : out.events) publish(channel::kEvent, e);
    if (out.gait) publish(channel::kGait, *out.gait);
    if (out.plan) publish(channel::kPlan, *out.plan);
    publish(channel::kAliengoCommand, out.command);
    return out.command;
  };

  for (;;) {
    const aliengo_state_t state = sim_tick(sim::sim_node_observe(node, sim_state));
    observer_tick(state);
    const aliengo_command_t command = controller_tick(state);
    // In lockstep the sim applies the answer to its last state (its utime is the state's).
    if (command.utime == sim::sim_utime(node, sim_state)) {
      std::vector<event_t> events;
      sim::sim_node_accept_command(node, sim_state, command, events);
      for (const event_t& e : events) publish(channel::kEvent, e);
    }
    if (sim::sim_node_done(node, sim_state)) break;
    sim::sim_node_advance(node, sim_state);
  }
  publish(channel::kEvent, sim::sim_end_event(node, sim_state, 0, 0));
  return "";
}

}  // namespace zimp::cli
