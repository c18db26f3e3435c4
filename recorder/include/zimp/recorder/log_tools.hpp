#pragma once
// The `zimp log` operations as functions (the verbs are thin shells over these). Each streams:
// memory stays constant however large the log. Inputs may be plain or zstd; an output path
// ending in ".zst" is written compressed.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_stats.hpp"

namespace zimp::recorder {

inline constexpr const char* kSessionChannel = "ZIMP_SESSION";

struct LogSummary {
  LogStats stats;
  std::uint64_t stream_bytes = 0;  // decompressed length
  std::uint64_t damaged_bytes = 0;
  std::uint64_t damaged_range_count = 0;
  std::vector<DamagedRange> damaged_ranges;  // the first LogReader::kMaxKeptRanges
  bool starts_with_session = false;
};
LogSummary summarize_log(const std::string& path);

// {"events", "duration_s", "receive_duration_s", "time_base", "channels": {...}, "damaged_bytes",
//  "damaged_ranges", ...}; duration_s is in message time when the log has zimp messages.
nlohmann::json summary_json(const std::string& path, const LogSummary& s);

struct CopyResult {
  std::uint64_t events_in = 0;
  std::uint64_t events_out = 0;
  std::uint64_t damaged_bytes = 0;
  std::uint64_t damaged_range_count = 0;
  std::vector<DamagedRange> damaged_ranges;
};

// Copies every intact event of IN for which `keep` is true to OUT (event numbers renumbered).
CopyResult copy_log(const std::string& in, const std::string& out, const std::function<bool(const LogEvent&)>& keep);
// Every intact event, in order: what `zimp log repair` does.
CopyResult repair_log(const std::string& in, const std::string& out);

// The utime an event is ordered and cut by: the message's utime for zimp types, else the
// receive timestamp.
std::int64_t event_utime(const LogEvent& ev);

// Merges logs by event_utime (stable: ties keep input order). The leading ZIMP_SESSION events of
// every input come first, so the output still starts with a session event.
CopyResult merge_logs(const std::vector<std::string>& inputs, const std::string& out);

// Manifest beside a log: PATH.json.
std::string manifest_path_for(const std::string& log_path);

struct VerifyResult {
  bool ok = true;
  std::vector<std::string> problems;  // why not ok
  std::vector<std::string> warnings;  // worth knowing, not a failure
  nlohmann::json report;              // the --json document
};
// Structure (no damage, session event first) and, when the manifest exists, its hash and counts.
VerifyResult verify_log(const std::string& path, const std::string& manifest_path);

}  // namespace zimp::recorder
