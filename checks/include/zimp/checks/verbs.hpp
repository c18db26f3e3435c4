#pragma once
// `zimp check`, `zimp campaign`, `zimp catalog` and `zimp analyze fft` (checks/README.md).

namespace CLI {
class App;
}

namespace zimp::checks {
void register_verbs(CLI::App& app, int& exit_code);
void register_analyze_verbs(CLI::App& analyze, int& exit_code);
}  // namespace zimp::checks
