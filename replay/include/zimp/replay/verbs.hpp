#pragma once
// The replay part's `zimp` verbs: `zimp session` (nodes against the plant) and `zimp replay`
// (a node against a log).

namespace CLI {
class App;
}

#include "zimp/replay/session.hpp"

namespace zimp::replay {

// `in_process` runs lockstep sessions in one process (cli/, which sees the plant and the
// controller, gives it); without one, every session runs the node binaries.
void register_verbs(CLI::App& app, int& exit_code, InProcessRunner in_process = {});
// `zimp replay` (verb_replay.cpp); register_verbs calls it.
void register_replay_verb(CLI::App& app, int& exit_code, InProcessRunner in_process = {});

}  // namespace zimp::replay
