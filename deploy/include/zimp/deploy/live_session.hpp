#pragma once
// `zimp live` without --dry-run, after every check passed (live.hpp): zimp-controller (the
// promoted binary and config), zimp-observer and zimp-bridge on a private LCM URL with the
// recorder in process, through replay's harness: every node watched, none outliving zimp, a node
// that dies named. The robot is zimp-sim in realtime under the bridge (--link sim) or the Aliengo
// (--link unitree: the bridge commands for the scenario's duration, then lies it down).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zimp/deploy/live.hpp"

namespace zimp::deploy {

struct LiveSessionOptions {
  LiveOptions checked;   // what run_live_checks passed
  std::string out_dir;   // empty: out/live/<UTC time>
  double stall_timeout_s = 5.0;
};

struct LiveSessionResult {
  std::string out_dir, log, lcm_url;
  double wall_time_s = 0.0;
  long recorder_drops = 0, recorder_gaps = 0;
  nlohmann::json processes = nlohmann::json::array();
  nlohmann::json bridge;  // zimp-bridge's --json summary (end, loop timing, supervisor mode, fault)
  std::string failure;    // empty: every node ended as it should and the supervisor saw no fault
  nlohmann::json to_json() const;
};

// zimp-bridge: $ZIMP_BRIDGE_BIN, the build tree's, PATH.
std::string bridge_binary();

// Throws InputError when a node cannot start (nothing is left running).
LiveSessionResult run_live_session(const LiveSessionOptions& o);

}  // namespace zimp::deploy
