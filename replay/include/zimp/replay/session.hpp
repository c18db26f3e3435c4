#pragma once
// `zimp session`: one scenario end to end through the harness. zimp-sim describes the scenario
// (--describe: the files it names, its duration), then zimp-controller and zimp-sim run on a
// private LCM URL with the recorder in process until the sim finishes (end of the scenario or a
// fall), and one log with its manifest is left in OUT, with the run's record OUT/session.json.

#include <string>

#include "zimp/replay/harness.hpp"

namespace zimp::replay {

struct SessionOptions {
  std::string scenario_path;
  std::string out_dir;
  std::string lcm_url;           // empty: a private udpm URL, its port reserved for the session
  double stall_timeout_s = 5.0;  // a node silent this long is hung (harness.hpp)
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
  long commands_rejected = 0;
  long recorder_drops = 0;  // messages the recorder could not queue
  long recorder_gaps = 0;   // missing by seq
  std::string failure;      // empty: the session ran to its end (harness.hpp); the log is kept either way
};

// Where the node binaries are: $ZIMP_SIM_BIN / $ZIMP_CONTROLLER_BIN, else the build tree's, else PATH.
std::string sim_binary();
std::string controller_binary();

// Throws InputError for a bad scenario (zimp-sim's one line), or when a node cannot start.
SessionResult run_session(const SessionOptions& options);

}  // namespace zimp::replay
