#pragma once
// Per-channel accounting over a stream of events: counts, bytes, rates, first/last message
// utime, and sequence gaps of zimp messages. The recorder's manifest and `zimp log info` both
// use it, so the two always agree.
//
// Two clocks: the receive time of each event (the log's timestamp) and the utime inside zimp
// messages (the publisher's clock: the robot's, or simulated time). They agree for a live
// recording; for a lockstep simulation they do not (50 s of simulated time can be received in
// 10 s), so rates and durations are taken in message time where the messages carry one.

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
  std::optional<std::int64_t> first_utime;  // message utime (zimp types), in log order
  std::optional<std::int64_t> last_utime;
  std::optional<std::int64_t> min_utime;  // extent of message time, whatever the order
  std::optional<std::int64_t> max_utime;
  std::optional<std::int64_t> last_seq;
  std::uint64_t gaps = 0;        // messages missing from the seq sequence
  std::uint64_t seq_resets = 0;  // seq went back or repeated (publisher restart, duplicate)
  std::uint64_t drops = 0;       // dropped by the recorder's queue (filled by the recorder)
  std::vector<SeqGap> gap_list;  // the first kMaxListedGaps runs
  static constexpr std::size_t kMaxListedGaps = 100;

  // (count - 1) / span of message utimes for zimp types, else of receive times; 0 below two
  // messages or for a zero span.
  double rate_hz() const;
  double receive_rate_hz() const;  // (count - 1) / span of receive times
  bool has_message_time() const { return min_utime.has_value(); }
};

class LogStats {
 public:
  void add(std::string_view channel, std::int64_t timestamp_us, const std::uint8_t* data, std::size_t size);
  void add_drops(std::string_view channel, std::uint64_t n);

  std::uint64_t events() const { return events_; }
  // The longest span of message time of any one channel when there are zimp messages (each
  // channel has one publisher, so one clock), else the span of receive time.
  double duration_s() const;
  double receive_duration_s() const;  // first to last receive time
  bool has_message_time() const { return has_message_time_; }
  std::optional<std::int64_t> first_timestamp_us() const { return first_; }
  std::optional<std::int64_t> last_timestamp_us() const { return last_; }
  std::uint64_t total_gaps() const;
  std::uint64_t total_drops() const;
  const std::map<std::string, ChannelStats, std::less<>>& channels() const { return channels_; }

  // {"NAME": {"count", "gaps", "rate_hz", "receive_rate_hz", "time_base", "drops", "seq_resets",
  //           "bytes", "type", "first_utime", "last_utime", "gap_list": [{"after_seq", "missing"}]}}
  // time_base is "message_utime" or "receive_time": the clock rate_hz was taken in.
  nlohmann::json channels_json() const;

 private:
  ChannelStats& channel(std::string_view name);
  std::map<std::string, ChannelStats, std::less<>> channels_;
  std::uint64_t events_ = 0;
  std::optional<std::int64_t> first_;
  std::optional<std::int64_t> last_;
  bool has_message_time_ = false;
};

}  // namespace zimp::recorder
