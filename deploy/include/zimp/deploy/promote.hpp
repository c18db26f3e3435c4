#pragma once
// `zimp promote` (README.md "Promotion"): the golden replay suite and a short check campaign run
// through one controller binary and config, and the promotion record they leave.

#include <string>

#include "zimp/deploy/promotion.hpp"

namespace zimp::deploy {

struct PromoteOptions {
  std::string controller;   // the zimp-controller binary to promote
  std::string config;       // its controller config
  std::string records_dir;  // where the record goes
  std::string suite;        // golden sessions (zimp replay --suite)
  std::string campaign;     // the check campaign; scenario.controller is set to `config`
  std::string work_dir;     // the suite's and campaign's output (empty: a fresh $TMPDIR/zimp-promote-*)
  std::string zimp;         // the zimp executable that runs `replay` and `campaign`
  int jobs = 2;             // campaign sessions at once
};

// Runs both, progress on stderr, writes the record (passed or not) and returns it. InputError for
// bad input (a missing binary or config, a config the controller refuses, a suite or campaign
// that cannot run: no record then).
PromotionRecord run_promote(const PromoteOptions& o);

}  // namespace zimp::deploy
