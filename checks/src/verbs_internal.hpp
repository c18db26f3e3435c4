#pragma once
// Internal: each verb of checks/ registers itself.
#include "zimp/cli/verb.hpp"

namespace zimp::checks {
void register_check(CLI::App& app, cli::VerbResult& result);
void register_campaign(CLI::App& app, cli::VerbResult& result);
void register_catalog(CLI::App& app, cli::VerbResult& result);
void register_analyze_fft(CLI::App& analyze, cli::VerbResult& result);
}  // namespace zimp::checks
