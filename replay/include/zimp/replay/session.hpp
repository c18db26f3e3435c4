#pragma once
// `zimp session`: one scenario end to end through the harness. zimp-sim describes the scenario
// (--describe: the files it names, its duration), then zimp-controller, zimp-observer (when the
// scenario names its config) and zimp-sim run on a private LCM URL with the recorder in process until the sim finishes (end of the scenario or a
// fall), and one log with its manifest is left in OUT, with the run's record OUT/session.json.

#include <functional>
#include <string>
#include <vector>

#include "zimp/replay/harness.hpp"

namespace zimp::replay {

// How the nodes run. Processes: the node binaries over the bus (harness.hpp), in any timing.
// InProcess (lockstep only): the same nodes' step functions called in one loop, each tick's
// messages handed to the recorder in the order the binaries publish them, so the log is the
// one the processes write, without the ~0.4 ms of bus traffic a tick costs between processes.
// Auto: in process for a lockstep scenario when a runner is given, else processes.
enum class Execution { Auto, Processes, InProcess };

// What an in-process run needs; the runner (the top of the tree, which sees the plant and the
// controller) fills the started recorder and returns "" or why the run failed.
struct InProcessRun {
  std::string scenario_path;
  std::string controller_config, robot_config, gait_config;  // as zimp-controller would get them
  std::string observer_config, arm_config, regime;            // as zimp-observer would (empty config: none runs)
  double payload_kg = 0.0;
  recorder::Recorder* recorder = nullptr;                     // started, without a bus
};
using InProcessRunner = std::function<std::string(const InProcessRun&)>;

struct SessionOptions {
  std::string scenario_path;
  std::string out_dir;
  std::string lcm_url;           // empty: a private udpm URL, its port reserved for the session
  double stall_timeout_s = 5.0;  // a node silent this long is hung (harness.hpp)
  Execution execution = Execution::Auto;
  InProcessRunner in_process;    // required for Execution::InProcess
};

struct SessionResult {
  std::string log_path;
  std::string manifest_path;  // the recorder's manifest (LOG.json); the runner's record is session.json
  bool fell = false;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double mean_forward_speed_mps = 0.0;  // base displacement along the start heading / sim time
  std::string lcm_url;
  std::string recorder;    // what wrote the log
  std::string controller;  // what answered the states
  std::string observer;    // what estimated the wrench ("none" when the scenario names no observer)
  std::string execution;   // "processes" or "in_process"
  long commands_rejected = 0;
  long recorder_drops = 0;  // messages the recorder could not queue
  long recorder_gaps = 0;   // missing by seq
  std::string failure;      // empty: the session ran to its end (harness.hpp); the log is kept either way
};

// Where the node binaries are: $ZIMP_SIM_BIN / $ZIMP_CONTROLLER_BIN / $ZIMP_OBSERVER_BIN, else the
// build tree's, else PATH.
std::string sim_binary();
std::string controller_binary();
std::string observer_binary();

// What zimp-sim says of a scenario (its --describe document: the sim owns the scenario format).
struct ScenarioFacts {
  std::string name, robot, timing, controller_config, robot_config, gait_config, sha256;
  std::string observer_config;  // empty: the scenario runs no observer
  std::string arm_config, regime;
  double payload_kg = 0.0;
  double duration_s = 0.0;
  std::vector<std::string> config_files;
  // What a node's config role ("controller", "robot", "gait", "observer", "arm", "payload",
  // "regime": the names of --describe-io's config_options) gets from this scenario; "" for none.
  std::string role(const std::string& which) const;
};
// Throws InputError with zimp-sim's one line for a bad scenario.
ScenarioFacts describe_scenario(const std::string& sim, const std::string& scenario);

// Throws InputError for a bad scenario (zimp-sim's one line), or when a node cannot start.
SessionResult run_session(const SessionOptions& options);

}  // namespace zimp::replay
