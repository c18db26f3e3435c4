#pragma once
// The sim part's `zimp` verbs: `zimp session` and `zimp analyze tf-validate`.

#include "zimp/cli/verb.hpp"

namespace CLI {
class App;
}

namespace zimp::sim {

void register_verbs(CLI::App& app, zimp::cli::VerbResult& result);             // session
void register_analyze_verbs(CLI::App& analyze, zimp::cli::VerbResult& result);  // tf-validate

}  // namespace zimp::sim
