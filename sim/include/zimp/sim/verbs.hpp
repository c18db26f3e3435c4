#pragma once
// The sim part's `zimp` verbs: `zimp session` and `zimp analyze tf-validate`.

namespace CLI {
class App;
}

namespace zimp::sim {

void register_verbs(CLI::App& app, int& exit_code);             // session
void register_analyze_verbs(CLI::App& analyze, int& exit_code);  // tf-validate

}  // namespace zimp::sim
