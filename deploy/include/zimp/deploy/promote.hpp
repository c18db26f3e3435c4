#pragma once
// `zimp promote` (README.md "Promotion"): the golden replay suite and a short check campaign run
// through one controller binary and config, and the promotion record they leave.

#include <string>

#include "zimp/controller/controller_params.hpp"
#include "zimp/deploy/promotion.hpp"

namespace zimp::deploy {

struct PromoteOptions {
  std::string controller;   // the zimp-controller binary to promote
  std::string config;       // its controller config
  std::string records_dir;  // where the record goes
  std::string suite;        // golden sessions (zimp replay --suite); empty: default_golden_suite
  std::string datasets_dir; // where the default suite is (datasets/)
  std::string campaign;     // the check campaign; scenario.controller is set to `config`
  std::string work_dir;     // the suite's and campaign's output (empty: a fresh $TMPDIR/zimp-promote-*)
  std::string zimp;         // the zimp executable that runs `replay` and `campaign`
  int jobs = 2;             // campaign sessions at once
};

// Runs both, progress on stderr, writes the record (passed or not) and returns it. InputError for
// bad input (a missing binary or config, a config the controller refuses, a suite or campaign
// that cannot run: no record then).
PromotionRecord run_promote(const PromoteOptions& o);

// The golden suite a controller config is promoted against when none is given: `sessions_live`
// under `datasets_dir` for one that solves beside the ticks (mpc.apply_after_ticks > 0; its
// goldens hold controller_live.yaml's outputs, d = 2), `sessions` otherwise (controller.yaml's).
std::string default_golden_suite(const std::string& datasets_dir, const controller::ControllerParams& config);

}  // namespace zimp::deploy
