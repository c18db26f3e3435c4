#pragma once
// One tick of zimp-bridge, without I/O: the robot's latest state through the state estimator (the
// ALIENGO_STATE the bus gets, base_source BASE_FROM_ESTIMATOR), and the controller's latest
// command through the safety supervisor (the command the robot gets). The shell (apps/) owns the
// clock, the robot link and the bus; it hands each tick the latest message of each input and
// when it arrived, on the robot's clock.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/deploy/state_estimator.hpp"
#include "zimp/deploy/supervisor.hpp"

namespace zimp::deploy {

inline constexpr const char* kBridgeName = "zimp-bridge";

struct BridgeParams {
  RobotParams robot;
  EstimatorParams estimator;
  SupervisorParams supervisor;
  std::vector<std::string> config_files;  // the bridge config, then the files it names
};

// datasets/configs/bridge.yaml: `bridge: {robot, estimator, supervisor}`, each a file relative
// to the bridge config's folder. InputError or ConfigError naming the file and field.
BridgeParams load_bridge_config(const std::string& path);

struct BridgeState {
  EstimatorState estimator;
  SupervisorState supervisor;
  bool have_published = false;
  int64_t last_robot_seq = 0;  // the robot state last published (each is published once)
  int64_t seq_state = 0, seq_event = 0, seq_command = 0;
  int64_t states_without_estimate = 0;
};

struct BridgeInput {
  int64_t now_us = 0;
  const aliengo_state_t* robot = nullptr;  // the link's latest (nullptr: none yet)
  int64_t robot_received_us = 0;
  // Every robot state that arrived since the last tick, oldest first (the last is `robot`): each
  // is estimated and published once. nullptr: only `robot`, when it is new.
  const std::vector<aliengo_state_t>* arrived = nullptr;
  const aliengo_command_t* command = nullptr;  // ALIENGO_COMMAND's latest (nullptr: none yet)
  int64_t command_received_us = 0;
  bool estop = false;
};

struct BridgeOutput {
  std::vector<aliengo_state_t> states;   // for ALIENGO_STATE: each new robot state, estimated
  aliengo_command_t command;             // for the robot link
  std::vector<event_t> events;           // for ZIMP_EVENT: "supervisor_fault", "supervisor_mode"
  SupervisorMode mode = SupervisorMode::Waiting;
};

BridgeOutput bridge_tick(const BridgeParams& p, BridgeState& s, const BridgeInput& in);

// A ZIMP_EVENT from the bridge: utime the robot's latest state's (the robot's clock).
event_t bridge_event(BridgeState& s, int64_t utime, const std::string& kind, const std::string& text, double value);

}  // namespace zimp::deploy
