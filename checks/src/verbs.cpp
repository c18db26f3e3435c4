#include "zimp/checks/verbs.hpp"

#include "verbs_internal.hpp"

namespace zimp::checks {

void register_verbs(CLI::App& app, cli::VerbResult& result) {
  register_check(app, result);
  register_campaign(app, result);
  register_catalog(app, result);
}

void register_analyze_verbs(CLI::App& analyze, cli::VerbResult& result) { register_analyze_fft(analyze, result); }

}  // namespace zimp::checks
