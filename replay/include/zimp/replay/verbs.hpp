#pragma once
// The replay part's `zimp` verbs: `zimp session` (nodes against the plant).

namespace CLI {
class App;
}

namespace zimp::replay {

void register_verbs(CLI::App& app, int& exit_code);

}  // namespace zimp::replay
