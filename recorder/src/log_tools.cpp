#include "zimp/recorder/log_tools.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "zimp/recorder/log_writer.hpp"
#include "zimp/common/sha256.hpp"
#include "zimp/recorder/zimp_message.hpp"

namespace zimp::recorder {
namespace {

nlohmann::json ranges_json(const std::vector<DamagedRange>& ranges) {
  nlohmann::json out = nlohmann::json::array();
  for (const DamagedRange& r : ranges) out.push_back({{"begin", r.begin}, {"end", r.end}, {"reason", r.reason}});
  return out;
}

void take_damage(const LogReader& reader, CopyResult& r) {
  r.damaged_bytes += reader.damaged_bytes();
  r.damaged_range_count += reader.damaged_range_count();
  for (const DamagedRange& d : reader.damaged_ranges()) r.damaged_ranges.push_back(d);
}

}  // namespace

std::int64_t event_utime(const LogEvent& ev) {
  const auto stamp = zimp_stamp(ev.data, ev.size);
  return stamp ? stamp->utime : ev.timestamp_us;
}

LogSummary summarize_log(const std::string& path) {
  LogSummary s;
  LogReader reader(path);
  while (const LogEvent* ev = reader.next()) {
    if (s.stats.events() == 0) s.starts_with_session = ev->channel == kSessionChannel;
    s.stats.add(ev->channel, ev->timestamp_us, ev->data, ev->size);
  }
  s.stream_bytes = reader.offset();
  s.damaged_bytes = reader.damaged_bytes();
  s.damaged_range_count = reader.damaged_range_count();
  s.damaged_ranges = reader.damaged_ranges();
  return s;
}

nlohmann::json summary_json(const std::string& path, const LogSummary& s) {
  nlohmann::json j;
  j["file"] = path;
  j["events"] = s.stats.events();
  j["duration_s"] = s.stats.duration_s();
  j["receive_duration_s"] = s.stats.receive_duration_s();
  j["time_base"] = s.stats.has_message_time() ? "message_utime" : "receive_time";
  j["channels"] = s.stats.channels_json();
  j["damaged_bytes"] = s.damaged_bytes;
  j["damaged_range_count"] = s.damaged_range_count;
  j["damaged_ranges"] = ranges_json(s.damaged_ranges);
  j["gaps"] = s.stats.total_gaps();
  j["bytes"] = s.stream_bytes;
  j["starts_with_session"] = s.starts_with_session;
  j["first_timestamp_us"] = s.stats.first_timestamp_us() ? nlohmann::json(*s.stats.first_timestamp_us()) : nlohmann::json(nullptr);
  j["last_timestamp_us"] = s.stats.last_timestamp_us() ? nlohmann::json(*s.stats.last_timestamp_us()) : nlohmann::json(nullptr);
  return j;
}

CopyResult copy_log(const std::string& in, const std::string& out, const std::function<bool(const LogEvent&)>& keep) {
  LogReader reader(in);
  LogWriter writer = LogWriter::for_path(out);
  CopyResult r;
  while (const LogEvent* ev = reader.next()) {
    ++r.events_in;
    if (!keep(*ev)) continue;
    writer.write(ev->timestamp_us, ev->channel, ev->data, ev->size);
    ++r.events_out;
  }
  writer.close();
  take_damage(reader, r);
  return r;
}

CopyResult repair_log(const std::string& in, const std::string& out) {
  return copy_log(in, out, [](const LogEvent&) { return true; });
}

CopyResult merge_logs(const std::vector<std::string>& inputs, const std::string& out) {
  std::vector<std::unique_ptr<LogReader>> readers;
  std::vector<const LogEvent*> heads;
  for (const std::string& path : inputs) {
    readers.push_back(std::make_unique<LogReader>(path));
    heads.push_back(readers.back()->next());
  }
  LogWriter writer = LogWriter::for_path(out);
  CopyResult r;
  auto emit = [&](std::size_t i) {
    const LogEvent* ev = heads[i];
    writer.write(ev->timestamp_us, ev->channel, ev->data, ev->size);
    ++r.events_in;
    ++r.events_out;
    heads[i] = readers[i]->next();
  };
  for (std::size_t i = 0; i < readers.size(); ++i) {
    while (heads[i] && heads[i]->channel == kSessionChannel) emit(i);
  }
  // A linear scan over the heads: merges are of a handful of logs, so no heap is needed.
  for (;;) {
    std::size_t best = heads.size();
    std::int64_t best_utime = 0;
    for (std::size_t i = 0; i < heads.size(); ++i) {
      if (!heads[i]) continue;
      const std::int64_t u = event_utime(*heads[i]);
      if (best == heads.size() || u < best_utime) {
        best = i;
        best_utime = u;
      }
    }
    if (best == heads.size()) break;
    emit(best);
  }
  writer.close();
  for (const auto& reader : readers) take_damage(*reader, r);
  return r;
}

std::string manifest_path_for(const std::string& log_path) { return log_path + ".json"; }

VerifyResult verify_log(const std::string& path, const std::string& manifest_path) {
  VerifyResult v;
  const LogSummary s = summarize_log(path);
  const std::string file_sha = sha256_file(path);
  nlohmann::json report;
  report["file"] = path;
  report["events"] = s.stats.events();
  report["damaged_bytes"] = s.damaged_bytes;
  report["damaged_ranges"] = ranges_json(s.damaged_ranges);
  report["sha256"] = file_sha;
  if (s.damaged_bytes > 0) {
    v.problems.push_back(std::to_string(s.damaged_bytes) + " damaged bytes in " + std::to_string(s.damaged_range_count) +
                         " range(s), first at byte " + std::to_string(s.damaged_ranges.front().begin));
  }
  if (s.stats.events() == 0) v.problems.push_back("no events");
  if (s.stats.events() > 0 && !s.starts_with_session) v.warnings.push_back("first event is not ZIMP_SESSION");

  nlohmann::json mreport = {{"path", manifest_path}, {"found", false}};
  std::error_code ec;
  if (std::filesystem::exists(manifest_path, ec)) {
    mreport["found"] = true;
    std::ifstream in(manifest_path);
    std::stringstream text;
    text << in.rdbuf();
    const nlohmann::json m = nlohmann::json::parse(text.str(), nullptr, false);
    if (m.is_discarded() || !m.is_object()) {
      v.problems.push_back(manifest_path + ": malformed JSON");
    } else {
      const std::string want_sha = m.value("sha256", "");
      mreport["sha256_match"] = want_sha == file_sha;
      if (want_sha != file_sha) v.problems.push_back("sha256 differs from the manifest's");
      const std::uint64_t want_events = m.value("events", std::uint64_t{0});
      mreport["events_match"] = want_events == s.stats.events();
      if (want_events != s.stats.events()) {
        v.problems.push_back("manifest says " + std::to_string(want_events) + " events, the log has " +
                             std::to_string(s.stats.events()));
      }
      bool counts_match = true;
      if (m.contains("channels") && m["channels"].is_object()) {
        for (const auto& [name, c] : m["channels"].items()) {
          const auto it = s.stats.channels().find(name);
          const std::uint64_t have = it == s.stats.channels().end() ? 0 : it->second.count;
          const std::uint64_t want = c.is_object() ? c.value("count", std::uint64_t{0}) : 0;
          if (have != want) {
            counts_match = false;
            v.problems.push_back(name + ": manifest says " + std::to_string(want) + " messages, the log has " +
                                 std::to_string(have));
          }
        }
      }
      mreport["counts_match"] = counts_match;
    }
  } else {
    v.warnings.push_back("no manifest at " + manifest_path);
  }
  report["manifest"] = mreport;
  v.ok = v.problems.empty();
  report["ok"] = v.ok;
  report["problems"] = v.problems;
  report["warnings"] = v.warnings;
  v.report = report;
  return v;
}

}  // namespace zimp::recorder
