#include "zimp/recorder/verbs.hpp"

#include <CLI/CLI.hpp>

#include "verbs_internal.hpp"

namespace zimp::recorder {

void register_verbs(CLI::App& app, int& exit_code) {
  register_record_verb(app, exit_code);
  CLI::App* log = app.add_subcommand("log", "inspect, cut, filter, merge, verify, repair and export LCM logs");
  log->require_subcommand(1);
  register_log_verbs(*log, exit_code);
  register_export_verb(*log, exit_code);
}

}  // namespace zimp::recorder
