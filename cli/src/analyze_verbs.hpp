#pragma once
// Internal: each analyze sub-verb registers itself on the `analyze` group.
#include "zimp/cli/verb.hpp"

namespace zimp::cli {
void register_analyze_zmp(CLI::App& analyze, VerbResult& result);
void register_analyze_bode(CLI::App& analyze, VerbResult& result);
void register_analyze_modes(CLI::App& analyze, VerbResult& result);
void register_analyze_advise(CLI::App& analyze, VerbResult& result);
}  // namespace zimp::cli
