#pragma once
// `zimp session`: one scenario end to end. Starts the recorder in-process (it writes ZIMP_SESSION
// first), the controller and the sim as processes on a private LCM URL, waits for the sim to finish (end of
// the scenario or a fall), stops the others cleanly, and leaves one log and its manifest.

#include <string>

namespace zimp::sim {

struct SessionOptions {
  std::string scenario_path;
  std::string out_dir;
  std::string lcm_url;  // empty: a private udpm URL, its port reserved for the session (cli/lcm_url.hpp)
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
};

// Throws zimp::ConfigError (bad scenario), recorder::RecorderError, or std::runtime_error (a process failed to start or
// exited badly; the message names it).
SessionResult run_session(const SessionOptions& options);

}  // namespace zimp::sim
