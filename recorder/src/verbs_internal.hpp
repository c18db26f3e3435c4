#pragma once
// Registration of each verb family (one file each) and the helpers they share.

#include "zimp/common/error.hpp"

namespace CLI {
class App;
}

namespace zimp::recorder {

void register_record_verb(CLI::App& app, int& exit_code);
void register_log_verbs(CLI::App& log, int& exit_code);
void register_export_verb(CLI::App& log, int& exit_code);

}  // namespace zimp::recorder
