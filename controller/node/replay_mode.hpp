#pragma once
// zimp-controller's replay mode (the same binary live control runs): `--describe-io` says which
// channels it reads and writes, and `--replay-feed FEED --replay-out OUT` steps the node over a
// feed that `zimp replay` (replay/) built from a log: each tick's inputs exactly as the recorded
// outputs name them, in recorded order, then the tick's ALIENGO_STATE. Both files are plain LCM
// logs, read and written with LCM's own LogFile: the controller needs no log library.

#include <string>

#include "zimp/controller/controller_params.hpp"

namespace zimp::controller {

// The --describe-io document (JSON text), the contract replay/ relies on (replay/README.md).
std::string describe_io();

// Steps a ControllerNode over FEED, writing its outputs to OUT in publishing order with each
// message's utime as the event time. Throws InputError on a feed it cannot read.
void replay_feed(ControllerParams params, const std::string& feed_path, const std::string& out_path);

}  // namespace zimp::controller
