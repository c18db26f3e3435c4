#pragma once
// Registration of each verb family (one file each) and the helpers they share.

#include <functional>

#include "zimp/cli/verb.hpp"

namespace zimp::recorder {

void register_record_verb(CLI::App& app, zimp::cli::VerbResult& result);
void register_log_verbs(CLI::App& log, zimp::cli::VerbResult& result);
void register_export_verb(CLI::App& log, zimp::cli::VerbResult& result);

// Runs a verb body, turning LogError (cannot open, disk full) into the one-line InputError.
int run_guarded(const std::function<int()>& body);

}  // namespace zimp::recorder
