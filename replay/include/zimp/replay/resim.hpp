#pragma once
// `zimp replay --resim LOG`: the simulated session's scenario run again closed loop (the configs
// its ZIMP_SESSION recorded, --config replacing the controller's) with this build, both logs
// checked by `zimp check`, the verdicts side by side.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zimp/replay/session.hpp"

namespace zimp::replay {

struct ResimOptions {
  std::string log;
  std::string config;   // replaces the recorded controller config's text
  std::string out_dir;  // the new session's folder (empty: a temporary one, removed)
  InProcessRunner in_process;
};

struct VerdictLine {
  std::string name;  // an invariant, or "fell" / "pass"
  nlohmann::json recorded, resimulated;
  bool recorded_pass = false, resimulated_pass = false;
  bool changed() const { return recorded != resimulated || recorded_pass != resimulated_pass; }
};

struct ResimResult {
  std::string log, resim_log;
  std::vector<VerdictLine> lines;
  double wall_time_s = 0.0;
  bool identical() const;
};

// Throws InputError for a log without recorded configs (not a simulated session) or a bad config.
ResimResult run_resim(const ResimOptions& options);
nlohmann::json to_json(const ResimResult& r);
std::string describe(const ResimResult& r);

}  // namespace zimp::replay
