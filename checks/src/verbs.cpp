#include "zimp/checks/verbs.hpp"

#include "verbs_internal.hpp"

namespace zimp::checks {

void register_verbs(CLI::App& app, int& exit_code) {
  register_check(app, exit_code);
  register_campaign(app, exit_code);
  register_catalog(app, exit_code);
}

void register_analyze_verbs(CLI::App& analyze, int& exit_code) {
  register_analyze_fft(analyze, exit_code);
  register_analyze_identify(analyze, exit_code);
}

}  // namespace zimp::checks
