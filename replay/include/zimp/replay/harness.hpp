#pragma once
// The harness: node binaries on a private LCM URL with the recorder in process. `zimp session`
// runs the nodes against the plant (zimp-sim is one of them); replay runs them against a log.
//
//   HarnessOptions h;  h.out_dir = "out/s";  h.recorder.output = "out/s/session.lcmlog";
//   h.nodes = {{"controller", {ctl, "--config", c}, "ALIENGO_COMMAND", false, 0.5},
//              {"sim", {sim, "--config", s}, "ALIENGO_STATE", true, 0.0}};
//   HarnessResult r = run_harness(h);   // r.failure empty: the run ended as it should
//
// Nodes start in order, each with `--lcm-url URL` appended and its stdout and stderr in
// OUT/NAME.out and OUT/NAME.err, and every one is watched (common/process.hpp: none outlives the
// harness). The run ends when a node marked `finishes_run` exits 0; the others are then stopped
// (SIGINT) and the recorder flushes the log. It fails at once, naming the node, its exit status
// and the last lines of its stderr, when a node exits otherwise, or when a node's heartbeat
// channel is silent for stall_timeout_s (hung: in lockstep every node waits on the one silent
// longest, which is the one named), or after time_limit_s, or on SIGINT/SIGTERM. Whatever
// happens the log up to that point is closed intact with its manifest.

#include <sys/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "zimp/common/process.hpp"
#include "zimp/recorder/recorder.hpp"

namespace zimp::replay {

struct NodeSpec {
  std::string name;               // "controller": messages and output file names
  std::vector<std::string> argv;  // --lcm-url URL is appended
  std::string heartbeat_channel;  // published while it runs ("": not watched for hangs)
  bool finishes_run = false;      // its exit 0 ends the run (zimp-sim at the end of the scenario)
  double settle_s = 0.0;          // wall time after its start before the next node (to subscribe)
  bool says_ready = false;        // the next node starts once its stdout says "ready" (node_ready.hpp), not after settle_s
  // SIGINT to SIGKILL at the end, at least (a bridge lying the robot down on its stop needs the
  // supervisor's damping and lie-down time, even when the run failed); 0: the harness's.
  double stop_grace_s = 0.0;
  // Signalled by the harness alone and once (its own process group, so a terminal's Ctrl-C is
  // the harness's to pass on), and SIGINT rather than SIGKILL if the harness itself dies.
  bool stops_in_order = false;
};

struct NodeRecord {
  std::string name;
  std::vector<std::string> argv;
  pid_t pid = -1;
  std::string stdout_path, stderr_path;
  std::optional<ExitStatus> status;  // how it ended (nullopt: never started)
};

struct HarnessOptions {
  std::string out_dir;
  std::string lcm_url;                  // empty: a private udpm URL, its port reserved for the run
  recorder::RecorderOptions recorder;   // output, session event; lcm_url is set by the harness
  std::vector<NodeSpec> nodes;          // started in order, stopped in reverse
  double time_limit_s = 600.0;          // wall time for the whole run
  double stall_timeout_s = 5.0;         // a heartbeat silent this long: the node is hung
  double startup_timeout_s = 120.0;     // for every heartbeat to appear once, and for a node to say `ready`
  double drain_s = 0.3;                 // after the finishing node: for the recorder's last messages
  double stop_grace_s = 5.0;            // SIGINT to SIGKILL when stopping a node
  // Called once every node runs (their pids known), e.g. to write a record a killed run leaves.
  std::function<void(const std::vector<NodeRecord>&)> on_started;
};

struct HarnessResult {
  std::string lcm_url;
  std::vector<NodeRecord> nodes;
  recorder::RecorderStatus recorder;
  double wall_time_s = 0.0;
  // Empty when the run ended as it should; else one paragraph naming the node and why,
  // "controller: killed by signal 9 (SIGKILL)" and the last lines of its stderr.
  std::string failure;
};

// Throws InputError when a node cannot be started or the recorder cannot open the bus or the log
// (nothing is left running).
HarnessResult run_harness(const HarnessOptions& options);

}  // namespace zimp::replay
