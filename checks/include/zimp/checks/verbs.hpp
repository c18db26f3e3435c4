#pragma once
// `zimp check`, `zimp campaign`, `zimp catalog` and `zimp analyze fft` (checks/README.md).

#include "zimp/cli/verb.hpp"

namespace zimp::checks {
void register_verbs(CLI::App& app, zimp::cli::VerbResult& result);
void register_analyze_verbs(CLI::App& analyze, zimp::cli::VerbResult& result);
}  // namespace zimp::checks
