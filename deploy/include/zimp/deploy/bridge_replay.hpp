#pragma once
// zimp-bridge --replay LOG: the bridge's ticks of a live log again, through this build's estimator
// and supervisor (bridge_tick, a pure step), each from what its ZIMP_BRIDGE_TICK record says it
// had in hand (the robot states on ZIMP_ROBOT_STATE and the command on ALIENGO_COMMAND it names,
// its clock, the e-stop), and compared with what the bridge published and sent: the estimated
// ALIENGO_STATE, the supervisor's ZIMP_EVENTs and the commands sent to the motors, bit for bit
// (replay/compare.hpp). A fault on the robot replays on a desk, with the config it ran or a new one.

#include <string>
#include <vector>

#include "zimp/deploy/bridge.hpp"
#include "zimp/replay/compare.hpp"

namespace zimp::deploy {

struct BridgeReplayResult {
  long ticks = 0;
  replay::Comparison comparison;
  bool identical() const { return comparison.differences == 0; }
};

// Throws InputError for a log without the bridge's records, or a record that names a state or
// command the log does not hold (the recorder lost it), naming the channel and seq.
BridgeReplayResult replay_bridge(const BridgeParams& params, const std::string& log);

}  // namespace zimp::deploy
