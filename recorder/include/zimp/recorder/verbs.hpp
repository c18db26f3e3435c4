#pragma once
// `zimp record` and `zimp log info|cut|filter|merge|verify|repair|export`.

#include "zimp/cli/verb.hpp"

namespace zimp::recorder {

void register_verbs(CLI::App& app, zimp::cli::VerbResult& result);

}  // namespace zimp::recorder
