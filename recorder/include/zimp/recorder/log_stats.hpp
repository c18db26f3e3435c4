#pragma once
// Per-channel accounting over a stream of events: counts, bytes, rates, first/last message
// utime, and sequence gaps of zimp messages. The recorder's manifest and `zimp log info` both
// use it, so the two always agree.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zimp::recorder {

// A run of missing sequence numbers: `missing` messages after `after_seq`.
struct SeqGap {
  std::int64_t after_seq = 0;
  std::int64_t missing = 0;
};

struct ChannelStats {
  std::uint64_t count = 0;
  std::uint64_t bytes = 0;  // message bytes
  std::string type;         // zimp type name, empty when the channel carries no zimp type
  std::int64_t first_timestamp_us = 0;  // receive time
  std::int64_t last_timestamp_us = 0;
  std::optional<std::int64_t> first_utime;  // message utime (zimp types)
  std::optional<std::int64_t> last_utime;
  std::optional<std::int64_t> last_seq;
  std::uint64_t gaps = 0;        // messages missing from the seq sequence
  std::uint64_t seq_resets = 0;  // seq went back or repeated (publisher restart, duplicate)
  std::uint64_t drops = 0;       // dropped by the recorder's queue (filled by the recorder)
  std::vector<SeqGap> gap_list;  // the first kMaxListedGaps runs
  static constexpr std::size_t kMaxListedGaps = 100;

  // (count - 1) / span of receive times; 0 below two messages.
  double rate_hz() const;
};

class LogStats {
 public:
  void add(std::string_view channel, std::int64_t timestamp_us, const std::uint8_t* data, std::size_t size);
  void add_drops(std::string_view channel, std::uint64_t n);

  std::uint64_t events() const { return events_; }
  double duration_s() const;  // first to last receive time
  std::optional<std::int64_t> first_timestamp_us() const { return first_; }
  std::optional<std::int64_t> last_timestamp_us() const { return last_; }
  std::uint64_t total_gaps() const;
  std::uint64_t total_drops() const;
  const std::map<std::string, ChannelStats, std::less<>>& channels() const { return channels_; }

  // {"NAME": {"count", "gaps", "rate_hz", "drops", "seq_resets", "bytes", "type",
  //           "first_utime", "last_utime", "gap_list": [{"after_seq", "missing"}]}}
  nlohmann::json channels_json() const;

 private:
  ChannelStats& channel(std::string_view name);
  std::map<std::string, ChannelStats, std::less<>> channels_;
  std::uint64_t events_ = 0;
  std::optional<std::int64_t> first_;
  std::optional<std::int64_t> last_;
};

}  // namespace zimp::recorder
