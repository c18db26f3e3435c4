#pragma once
// deploy/'s `zimp` verbs: `zimp promote` (the promotion gate) and `zimp live` (its checks; the
// live session). cli/src/main.cpp registers them when this header exists.

namespace CLI {
class App;
}

namespace zimp::deploy {

void register_verbs(CLI::App& app, int& exit_code);

}  // namespace zimp::deploy
