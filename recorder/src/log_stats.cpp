#include "zimp/recorder/log_stats.hpp"

#include <algorithm>

#include "zimp/recorder/zimp_message.hpp"

namespace zimp::recorder {

double ChannelStats::rate_hz() const {
  const double span = static_cast<double>(last_timestamp_us - first_timestamp_us) * 1e-6;
  return count >= 2 && span > 0 ? static_cast<double>(count - 1) / span : 0.0;
}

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

double LogStats::duration_s() const { return first_ ? static_cast<double>(*last_ - *first_) * 1e-6 : 0.0; }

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
