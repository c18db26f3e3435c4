#pragma once
// `zimp check` over a log file: reads the log (past any damage, with the recorder's reader), decodes the channels the
// checks use and streams them through a SessionChecker. Parameters come from the session's own
// configs (ZIMP_SESSION) where it carries them, else from datasets/configs; thresholds from the
// scenario named on the command line, else the one in the session, else the defaults.

#include <optional>
#include <string>

#include "zimp/checks/session_checker.hpp"

namespace zimp::checks {

struct LogCheckOptions {
  std::string log_path;
  std::optional<std::string> scenario_path;
  std::optional<double> payload_kg;  // overrides the scenario's payload (kinematic CoM only)
  std::string config_dir;            // robot and arm configs when the log carries none
  bool record_series = false;
};

struct LogReadStats {
  long long bytes = 0;     // file size
  long long events = 0;    // events read
  long long decode_errors = 0;
  long long damaged_bytes = 0;  // skipped: they belong to no intact event
  long long damaged_ranges = 0;
};

struct SessionInfo {
  std::string session_id;
  std::string scenario;
  std::string source;  // "sim", "hardware", "replay", "unknown", or "" without ZIMP_SESSION
  std::string scenario_text;  // the scenario the thresholds came from ("" for defaults)
};

struct LogCheckResult {
  Verdict verdict;
  SessionSeries series;
  SessionInfo session;
  LogReadStats stats;
  double payload_kg = 0.0;
  Thresholds thresholds;  // the ones the verdict used
};

// Throws InputError naming the file (unreadable, not a log, no ALIENGO_STATE) or the
// scenario's field (bad threshold).
LogCheckResult check_log(const LogCheckOptions& options);

}  // namespace zimp::checks
