#pragma once
// Recorded against replayed outputs, message by message (the i-th message of a channel against
// the i-th): equal bytes are identical; otherwise every field (lcm_schema's columns, "tau_ff[3]",
// "inputs[0].seq") is compared bit for bit, or within a tolerance |a - b| <= max(ABS, REL *
// max(|a|, |b|)) for the fields a rule names, or not at all for ignored ones.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "zimp/replay/feed.hpp"

namespace zimp::replay {

// Names a field as "CHANNEL.field" or "field", with or without indices ("tau_ff" covers
// "tau_ff[3]"; "ZIMP_PLAN.grf" every force of every plan).
struct FieldRule {
  std::string pattern;
  bool ignore = false;
  double abs = 0.0, rel = 0.0;
};
// "FIELD=ABS[,REL]"; throws InputError naming the option.
FieldRule parse_tolerance(const std::string& text);

struct Divergence {
  std::int64_t utime = 0, seq = 0;
  std::string channel, field, recorded, replayed;
};

struct FieldSummary {
  std::string field;  // "ALIENGO_COMMAND.tau_ff"
  long messages = 0;  // messages where it differs
  double max_abs = 0.0, max_rel = 0.0;
  std::string first_column;          // where it first differs ("tau_ff[3]"), for the report's figure
};

struct Comparison {
  long compared = 0;     // recorded messages compared (a missing replayed one counts)
  long differences = 0;  // messages with a difference
  std::optional<Divergence> first;  // in recorded order
  std::vector<FieldSummary> fields;
};

// The numeric value of COLUMN in each message of CHANNEL with utime in [from, to), as (utime, value).
std::vector<std::pair<std::int64_t, double>> field_over_time(const std::vector<Output>& outputs, const std::string& channel,
                                                             const std::string& column, std::int64_t from, std::int64_t to);

Comparison compare_outputs(const std::vector<Output>& recorded, const std::vector<Output>& replayed,
                           const std::vector<FieldRule>& rules);

}  // namespace zimp::replay
