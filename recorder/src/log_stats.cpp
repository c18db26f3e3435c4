#include "zimp/recorder/log_stats.hpp"

#include <algorithm>

#include "zimp/recorder/zimp_message.hpp"

namespace zimp::recorder {

namespace {

double rate_over(std::uint64_t count, std::int64_t first_us, std::int64_t last_us) {
  const double span = static_cast<double>(last_us - first_us) * 1e-6;
  return count >= 2 && span > 0 ? static_cast<double>(count - 1) / span : 0.0;
}

void widen(std::optional<std::int64_t>& lo, std::optional<std::int64_t>& hi, std::int64_t v) {
  lo = lo ? std::min(*lo, v) : v;
  hi = hi ? std::max(*hi, v) : v;
}

}  // namespace

double ChannelStats::rate_hz() const {
  return has_message_time() ? rate_over(count, *min_utime, *max_utime) : receive_rate_hz();
}

double ChannelStats::receive_rate_hz() const { return rate_over(count, first_timestamp_us, last_timestamp_us); }

ChannelStats& LogStats::channel(std::string_view name) {
  auto it = channels_.find(name);
  if (it == channels_.end()) it = channels_.emplace(std::string(name), ChannelStats{}).first;
  return it->second;
}

void LogStats::add(std::string_view name, std::int64_t timestamp_us, const std::uint8_t* data, std::size_t size) {
  ++events_;
  if (!first_ || timestamp_us < *first_) first_ = timestamp_us;
  if (!last_ || timestamp_us > *last_) last_ = timestamp_us;
  ChannelStats& c = channel(name);
  if (c.count == 0) c.first_timestamp_us = timestamp_us;
  c.first_timestamp_us = std::min(c.first_timestamp_us, timestamp_us);
  c.last_timestamp_us = std::max(c.last_timestamp_us, timestamp_us);
  ++c.count;
  c.bytes += size;
  const auto stamp = zimp_stamp(data, size);
  if (!stamp) return;
  if (c.type.empty()) c.type = stamp->type_name;
  if (!c.first_utime) c.first_utime = stamp->utime;
  c.last_utime = stamp->utime;
  widen(c.min_utime, c.max_utime, stamp->utime);
  has_message_time_ = true;
  if (c.last_seq) {
    if (stamp->seq > *c.last_seq + 1) {
      const std::int64_t missing = stamp->seq - *c.last_seq - 1;
      c.gaps += static_cast<std::uint64_t>(missing);
      if (c.gap_list.size() < ChannelStats::kMaxListedGaps) c.gap_list.push_back({*c.last_seq, missing});
    } else if (stamp->seq <= *c.last_seq) {
      ++c.seq_resets;
    }
  }
  c.last_seq = stamp->seq;
}

void LogStats::add_drops(std::string_view name, std::uint64_t n) { channel(name).drops += n; }

double LogStats::duration_s() const {
  // Per channel, never across channels: each has one publisher and so one clock, and the
  // recorder's own ZIMP_SESSION is stamped with the wall clock while a simulation's start at 0.
  if (!has_message_time()) return receive_duration_s();
  std::int64_t longest = 0;
  for (const auto& [name, c] : channels_) {
    if (c.has_message_time()) longest = std::max(longest, *c.max_utime - *c.min_utime);
  }
  return static_cast<double>(longest) * 1e-6;
}

double LogStats::receive_duration_s() const {
  return first_ ? static_cast<double>(*last_ - *first_) * 1e-6 : 0.0;
}

std::uint64_t LogStats::total_gaps() const {
  std::uint64_t n = 0;
  for (const auto& [name, c] : channels_) n += c.gaps;
  return n;
}

std::uint64_t LogStats::total_drops() const {
  std::uint64_t n = 0;
  for (const auto& [name, c] : channels_) n += c.drops;
  return n;
}

nlohmann::json LogStats::channels_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, c] : channels_) {
    nlohmann::json gaps = nlohmann::json::array();
    for (const SeqGap& g : c.gap_list) gaps.push_back({{"after_seq", g.after_seq}, {"missing", g.missing}});
    nlohmann::json j = {{"count", c.count},
                        {"gaps", c.gaps},
                        {"rate_hz", c.rate_hz()},
                        {"receive_rate_hz", c.receive_rate_hz()},
                        {"time_base", c.has_message_time() ? "message_utime" : "receive_time"},
                        {"drops", c.drops},
                        {"seq_resets", c.seq_resets},
                        {"bytes", c.bytes},
                        {"type", c.type.empty() ? nlohmann::json(nullptr) : nlohmann::json("zimp." + c.type)},
                        {"first_utime", c.first_utime ? nlohmann::json(*c.first_utime) : nlohmann::json(nullptr)},
                        {"last_utime", c.last_utime ? nlohmann::json(*c.last_utime) : nlohmann::json(nullptr)},
                        {"gap_list", gaps}};
    out[name] = j;
  }
  return out;
}

}  // namespace zimp::recorder
