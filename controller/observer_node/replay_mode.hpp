#pragma once
// zimp-observer's replay mode (the same binary live estimation runs), on the pattern of
// zimp-controller's (node_replay/replay_io.hpp): `--describe-io` says which channels it reads and
// writes, `--replay-feed FEED --replay-out OUT` steps the node over the feed `zimp replay` built.

#include <string>

#include "zimp/controller/observer.hpp"

namespace zimp::controller {

std::string describe_observer_io();

// Steps an ObserverNode over FEED, writing its outputs to OUT in publishing order (events, then
// the wrench). Throws InputError on a feed it cannot read.
void replay_observer_feed(ObserverParams params, const std::string& feed_path, const std::string& out_path);

}  // namespace zimp::controller
