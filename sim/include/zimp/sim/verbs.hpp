#pragma once
// The sim part's `zimp` verb: `zimp analyze tf-validate`.

namespace CLI {
class App;
}

namespace zimp::sim {

void register_analyze_verbs(CLI::App& analyze, int& exit_code);

}  // namespace zimp::sim
