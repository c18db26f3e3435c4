#pragma once
// `zimp replay`: a node binary over a recorded log in its replay mode (the feed, feed.hpp), its
// outputs compared with the recorded ones (compare.hpp); and the golden suite over a folder.

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zimp/replay/compare.hpp"

namespace zimp::replay {

struct ReplayOptions {
  std::string log;
  std::string node = "zimp-controller";
  std::string config;   // replaces the recorded controller config (the node's "controller" role)
  std::string out;      // the replayed log (empty: a temporary one, removed)
  std::vector<FieldRule> rules;  // --tolerance / --ignore, after the node's machine measurements
  bool compare_measurements = false;  // compare the fields the node lists as machine measurements
  std::ostream* notes = nullptr;      // where a build difference is said before the comparison
};

struct ReplayResult {
  std::string log, node;
  Comparison comparison;
  long steps = 0;
  double wall_time_s = 0.0;     // the whole replay: reading, the node's run, the comparison
  double feed_time_s = 0.0;     // reading the log and writing the feed
  double node_time_s = 0.0;     // the node process alone
  double compare_time_s = 0.0;  // reading the node's outputs and comparing
  double log_duration_s = 0.0;  // first to last replayed tick, message time
  std::string recorded_build;   // "VERSION GIT_COMMIT" of the node that made the log (ZIMP_SESSION), or "unknown"
  std::string replay_build;     // of the node binary replayed
  std::string damage;           // where the log's damage stopped the replay (empty: none)
  std::vector<Output> recorded; // the node's recorded outputs of the steps replayed
  std::vector<Output> replayed; // the node's outputs
  bool identical() const { return comparison.differences == 0; }
};

// Throws InputError for bad input (unknown node, a log without its inputs, another schema,
// a bad config: the node's own line), std::runtime_error when the node fails otherwise.
ReplayResult run_replay(const ReplayOptions& options);

nlohmann::json to_json(const ReplayResult& r);
// A comparison's part of to_json: identical, compared, differences, first_divergence (or null)
// and the per-field summary, for any replayer that compares through compare_outputs.
nlohmann::json comparison_json(const Comparison& c);
// Its text: "identical, N messages" or "K of N messages differ", each followed by `after_count`,
// then the first divergence and the per-field summary.
std::string describe_comparison(const Comparison& c, const std::string& after_count);
// "NODE: recorded by build A, replayed with build B" when they differ, else empty.
std::string build_note(const ReplayResult& r);
// "identical: 512 messages, 10.0 s of log in 0.41 s (24x)" or the first divergence and summary.
std::string describe(const ReplayResult& r);

// `--report DIR`: DIR/index.html with the first divergence, the per-field summary and, for the
// first differing element of up to kReportFields fields, recorded and replayed values over time
// from 0.5 s before the first divergence to 2 s after it (DIR/FIELD.png, .csv, .gp).
inline constexpr std::size_t kReportFields = 6;
void write_report(const ReplayResult& r, const std::string& dir);

// Rewrites LOG with the replayed outputs in place of the recorded ones of the steps replayed
// (the inputs and everything else as they were): what `--suite --update` does to a golden.
void rewrite_outputs(const std::string& log, const ReplayResult& r, const std::string& tick_output);

// The golden logs of a folder (*.lcmlog, *.lcmlog.zst), sorted.
std::vector<std::string> suite_logs(const std::string& dir);

}  // namespace zimp::replay
