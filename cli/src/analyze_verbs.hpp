#pragma once
// Internal: each analyze sub-verb registers itself on the `analyze` group.

namespace CLI {
class App;
}

namespace zimp::cli {
void register_analyze_zmp(CLI::App& analyze, int& exit_code);
void register_analyze_bode(CLI::App& analyze, int& exit_code);
void register_analyze_modes(CLI::App& analyze, int& exit_code);
void register_analyze_advise(CLI::App& analyze, int& exit_code);
}  // namespace zimp::cli
