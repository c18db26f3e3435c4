#include "zimp/replay/replay.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "node_configs.hpp"
#include "work_dir.hpp"
#include "wire.hpp"
#include "zimp/channels.hpp"
#include "zimp/recorder/recorder.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/process.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_writer.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::replay {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The replayed log: the recorded ZIMP_SESSION marked as a replay, then the node's outputs.
void write_replayed_log(const std::string& path, const std::vector<std::uint8_t>& session_bytes, const ReplayResult& r) {
  recorder::LogWriter w = recorder::LogWriter::for_path(path);
  session_t s;
  if (!session_bytes.empty() && safe_decode(session_bytes.data(), session_bytes.size(), s)) {
    s.source = session_t::SOURCE_REPLAY;
    s.note = "zimp replay of " + r.log + " through " + r.node;
    const recorder::BuildInfo b = recorder::this_build(r.node);
    s.builds.push_back(build_id_t{b.binary, b.version, b.git_commit, b.float_flags});
    s.n_builds = static_cast<int32_t>(s.builds.size());
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(s.getEncodedSize()));
    s.encode(buf.data(), 0, static_cast<int>(buf.size()));
    w.write(s.utime, channel::kSession, buf.data(), buf.size());
  }
  for (const Output& o : r.replayed) w.write(o.utime, o.channel, o.bytes.data(), o.bytes.size());
  w.close();
}

// A field's value as JSON: a number when it is one (finite), its text otherwise.
nlohmann::json value_json_text(const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (!v.empty() && end != nullptr && *end == '\0' && std::isfinite(x)) return x;
  return v;
}

// The build of the node that made the log, as the session event lists it (binary by file name).
std::string recorded_build(const std::vector<std::uint8_t>& session_bytes, const std::string& node) {
  session_t s;
  if (session_bytes.empty() || !safe_decode(session_bytes.data(), session_bytes.size(), s)) return "unknown";
  for (const build_id_t& b : s.builds) {
    if (fs::path(b.binary).filename() == node) return b.version + " " + b.git_commit + " (" + b.float_flags + ")";
  }
  return "unknown";
}

}  // namespace

std::string build_note(const ReplayResult& r) {
  if (r.recorded_build == r.replay_build) return {};
  return r.node + ": recorded by build " + r.recorded_build + ", replayed with build " + r.replay_build;
}

ReplayResult run_replay(const ReplayOptions& o) {
  const auto t0 = Clock::now();
  const NodeIo io = describe_node(o.node);
  WorkDir work;
  const std::string feed = work / "feed.lcmlog", out = work / "replayed.lcmlog";
  const auto t_feed = Clock::now();
  RecordedLog rec = build_feed(o.log, io, feed);
  const double feed_time_s = since(t_feed);
  std::vector<std::string> argv{io.binary};
  for (const std::string& a : node_config_args(rec.session, io, o.config, work / "configs", o.log)) argv.push_back(a);
  argv.insert(argv.end(), {io.replay_options[0], feed, io.replay_options[1], out});

  const auto t_node = Clock::now();
  Process p = Process::start({io.node, argv, work / "node.out", work / "node.err"});
  // The recorded outputs are read while the node runs (a second read of the log; feed.hpp). On
  // an error here, p's destructor stops the node.
  std::vector<Output> recorded = recorded_outputs(o.log, io, rec);
  const ExitStatus status = p.wait();
  ReplayResult r;
  r.node_time_s = since(t_node);
  r.feed_time_s = feed_time_s;
  if (!status.ok()) {
    std::string line = p.last_stderr_lines(1);
    if (status.code == kExitBadInput) throw InputError(line);
    throw std::runtime_error(io.node + " (replay mode) " + status.describe() + ": " + p.last_stderr_lines(5));
  }
  r.log = o.log;
  r.node = io.node;
  r.steps = rec.steps;
  r.recorded_build = recorded_build(rec.session, io.node);
  r.replay_build = io.build;
  r.damage = rec.damage;
  r.log_duration_s = 1e-6 * static_cast<double>(rec.last_tick_utime - rec.first_tick_utime);
  const auto t_compare = Clock::now();
  r.replayed = read_outputs(out, io);
  std::vector<FieldRule> rules;
  if (!o.compare_measurements) {
    for (const std::string& f : io.machine_measurements) rules.push_back({f, true});
  }
  rules.insert(rules.end(), o.rules.begin(), o.rules.end());
  if (const std::string note = build_note(r); !note.empty() && o.notes != nullptr) *o.notes << "zimp replay: note: " << note << "\n";
  r.comparison = compare_outputs(recorded, r.replayed, rules);
  r.compare_time_s = since(t_compare);
  r.recorded = std::move(recorded);
  if (!o.out.empty()) write_replayed_log(o.out, rec.session, r);
  r.wall_time_s = since(t0);
  return r;
}

nlohmann::json comparison_json(const Comparison& c) {
  nlohmann::json first = nullptr;
  if (const auto& d = c.first) {
    first = {{"utime", d->utime}, {"channel", d->channel}, {"seq", d->seq}, {"field", d->field},
             {"recorded", value_json_text(d->recorded)}, {"replayed", value_json_text(d->replayed)}};
  }
  nlohmann::json fields = nlohmann::json::array();
  for (const FieldSummary& f : c.fields) {
    fields.push_back({{"field", f.field}, {"messages", f.messages}, {"max_abs", f.max_abs}, {"max_rel", f.max_rel}});
  }
  return {{"identical", c.differences == 0}, {"compared", c.compared}, {"differences", c.differences},
          {"first_divergence", first}, {"fields", fields}};
}

nlohmann::json to_json(const ReplayResult& r) {
  nlohmann::json j = comparison_json(r.comparison);
  j["wall_time_s"] = r.wall_time_s;
  j["log_duration_s"] = r.log_duration_s;
  j["log"] = r.log;
  j["node"] = r.node;
  j["steps"] = r.steps;
  j["recorded_build"] = r.recorded_build;
  j["replay_build"] = r.replay_build;
  j["feed_time_s"] = r.feed_time_s;
  j["node_time_s"] = r.node_time_s;
  j["compare_time_s"] = r.compare_time_s;
  if (!r.damage.empty()) j["stopped_at"] = r.damage;
  return j;
}

std::string describe_comparison(const Comparison& c, const std::string& after_count) {
  if (c.differences == 0) return "identical, " + std::to_string(c.compared) + " messages" + after_count + "\n";
  const Divergence& d = *c.first;
  std::string s = std::to_string(c.differences) + " of " + std::to_string(c.compared) + " messages differ" + after_count + "\n";
  s += "  first divergence: utime " + std::to_string(d.utime) + " " + d.channel + " seq " + std::to_string(d.seq) + " " +
       d.field + ": recorded " + d.recorded + ", replayed " + d.replayed + "\n";
  for (const FieldSummary& f : c.fields) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-40s %6ld messages, max abs %.3g, max rel %.3g\n", f.field.c_str(), f.messages,
                  f.max_abs, f.max_rel);
    s += line;
  }
  return s;
}

std::string describe(const ReplayResult& r) {
  char speed[160];
  std::snprintf(speed, sizeof speed, "; %ld steps, %.2f s of log in %.2f s (%.1fx real time)", r.steps, r.log_duration_s,
                r.wall_time_s, r.wall_time_s > 0 ? r.log_duration_s / r.wall_time_s : 0.0);
  return r.log + " through " + r.node + ": " + describe_comparison(r.comparison, speed);
}

void rewrite_outputs(const std::string& log, const ReplayResult& r, const std::string& tick_output) {
  // The replayed outputs of each step, by the tick they name, in publishing order.
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<const Output*>> by_step;
  for (const Output& o : r.replayed) by_step[{o.tick_seq, o.tick_utime}].push_back(&o);
  const NodeIo io = describe_node(r.node);
  const std::string tmp = log + ".update" + (recorder::has_zst_suffix(log) ? ".zst" : "");
  {
    recorder::LogWriter w(tmp, recorder::has_zst_suffix(log));
    recorder::LogReader reader(log);
    while (const recorder::LogEvent* ev = reader.next()) {
      if (reader.damaged_bytes() > 0) break;  // the golden ends where the replay stopped
      const std::string ch(ev->channel);
      if (io.is_output(ch)) {
        const auto h = decode_header(ch, ev->data, ev->size);
        std::int64_t tick_seq = -1, tick_utime = 0;
        if (h && (ch != channel::kEvent || h->source == io.event_source)) {
          for (const input_ref_t& ref : h->inputs) {
            if (ref.channel == io.tick) {
              tick_seq = ref.seq;
              tick_utime = ref.utime;
              break;
            }
          }
        }
        const auto it = by_step.find({tick_seq, tick_utime});
        if (tick_seq >= 0 && it != by_step.end()) {
          if (ch == tick_output) {  // the step's new outputs where its last one was
            for (const Output* o : it->second) w.write(ev->timestamp_us, o->channel, o->bytes.data(), o->bytes.size());
          }
          continue;
        }
      }
      w.write(ev->timestamp_us, ch, ev->data, ev->size);
    }
    w.close();
  }
  fs::rename(tmp, log);
}

std::vector<std::string> suite_logs(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("--suite '" + dir + "': not a folder");
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    auto ends = [&](const std::string& s) { return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0; };
    if (e.is_regular_file() && (ends(".lcmlog") || ends(".lcmlog.zst"))) logs.push_back(e.path().string());
  }
  std::sort(logs.begin(), logs.end());
  if (logs.empty()) throw InputError("--suite '" + dir + "': no *.lcmlog or *.lcmlog.zst");
  return logs;
}

}  // namespace zimp::replay
