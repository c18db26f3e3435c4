// zimp session --scenario FILE --out DIR [--json]   (filled in by the session runner)
#include <CLI/CLI.hpp>

#include "zimp/sim/verbs.hpp"

namespace zimp::sim {
void register_verbs(CLI::App&, cli::VerbResult&) {}
}  // namespace zimp::sim
