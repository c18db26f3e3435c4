#include "zimp/recorder/verbs.hpp"

#include <CLI/CLI.hpp>

#include "verbs_internal.hpp"

namespace zimp::recorder {

void register_verbs(CLI::App& app, zimp::cli::VerbResult& result) {
  register_record_verb(app, result);
  CLI::App* log = app.add_subcommand("log", "inspect, cut, filter, merge, verify, repair and export LCM logs");
  log->require_subcommand(1);
  register_log_verbs(*log, result);
  register_export_verb(*log, result);
}

}  // namespace zimp::recorder
