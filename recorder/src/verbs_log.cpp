// zimp log info|repair|verify|cut|filter|merge
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <regex>
#include <unordered_map>

#include "verbs_internal.hpp"
#include "zimp/recorder/log_tools.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"

namespace zimp::recorder {

using zimp::InputError;
using zimp::kExitFailed;
using zimp::kExitOk;

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

void print_damage_line(const std::string& prefix, std::uint64_t bytes, std::uint64_t ranges,
                       const std::vector<DamagedRange>& list) {
  if (bytes == 0) return;
  std::cout << prefix << bytes << " damaged bytes in " << ranges << " range(s)";
  if (!list.empty()) std::cout << ", first [" << list.front().begin << ", " << list.front().end << "): " << list.front().reason;
  std::cout << "\n";
}

struct InfoOptions {
  std::string path;
  bool json = false;
};

int run_info(const InfoOptions& opt) {
  const LogSummary s = summarize_log(opt.path);
  if (opt.json) {
    zimp::print_json(summary_json(opt.path, s));
    return kExitOk;
  }
  const std::string duration =
      s.stats.has_message_time()
          ? fmt("%.3f", s.stats.duration_s()) + " s of message time (received over " +
                fmt("%.3f", s.stats.receive_duration_s()) + " s)"
          : fmt("%.3f", s.stats.duration_s()) + " s";
  std::cout << opt.path << ": " << s.stats.events() << " events, " << duration << ", " << s.stream_bytes << " bytes, " << s.stats.total_gaps() << " missing by seq, " << s.damaged_bytes
            << " damaged bytes\n";
  print_damage_line("  ", s.damaged_bytes, s.damaged_range_count, s.damaged_ranges);
  std::printf("  %-20s %-20s %10s %10s %8s %8s\n", "channel", "type", "count", "rate_hz", "gaps", "resets");
  for (const auto& [name, c] : s.stats.channels()) {
    std::printf("  %-20s %-20s %10llu %10.2f %8llu %8llu\n", name.c_str(), c.type.empty() ? "-" : c.type.c_str(),
                static_cast<unsigned long long>(c.count), c.rate_hz(), static_cast<unsigned long long>(c.gaps),
                static_cast<unsigned long long>(c.seq_resets));
  }
  std::fflush(stdout);
  return kExitOk;
}

void check_distinct(const std::string& in, const std::string& out) {
  if (in == out) throw InputError(out + ": output must differ from the input");
}

nlohmann::json copy_json(const CopyResult& r, const std::string& out) {
  nlohmann::json ranges = nlohmann::json::array();
  for (const DamagedRange& d : r.damaged_ranges) ranges.push_back({{"begin", d.begin}, {"end", d.end}, {"reason", d.reason}});
  return {{"output", out},           {"events_in", r.events_in},     {"events_out", r.events_out},
          {"damaged_bytes", r.damaged_bytes}, {"damaged_range_count", r.damaged_range_count}, {"damaged_ranges", ranges}};
}

struct RepairOptions {
  std::string in, out;
  bool json = false;
};

int run_repair(const RepairOptions& opt) {
  check_distinct(opt.in, opt.out);
  const CopyResult r = repair_log(opt.in, opt.out);
  if (opt.json) {
    nlohmann::json j = copy_json(r, opt.out);
    j["recovered_events"] = r.events_out;
    zimp::print_json(j);
  } else {
    std::cout << "recovered " << r.events_out << " events from " << opt.in << " into " << opt.out << "\n";
    print_damage_line("skipped ", r.damaged_bytes, r.damaged_range_count, r.damaged_ranges);
  }
  return kExitOk;
}

struct VerifyOptions {
  std::string path, manifest;
  bool json = false;
};

int run_verify(const VerifyOptions& opt) {
  const VerifyResult v = verify_log(opt.path, opt.manifest.empty() ? manifest_path_for(opt.path) : opt.manifest);
  if (opt.json) {
    zimp::print_json(v.report);
  } else {
    std::cout << opt.path << ": " << (v.ok ? "ok" : "FAILED") << " (" << v.report["events"].get<std::uint64_t>()
              << " events, sha256 " << v.report["sha256"].get<std::string>() << ")\n";
    for (const auto& p : v.problems) std::cout << "  problem: " << p << "\n";
    for (const auto& w : v.warnings) std::cout << "  warning: " << w << "\n";
  }
  return v.ok ? kExitOk : kExitFailed;
}

struct CutOptions {
  std::string in, out;
  std::optional<std::int64_t> from, to;
  std::optional<double> from_s, to_s;
  bool json = false;
};

int run_cut(const CutOptions& opt) {
  check_distinct(opt.in, opt.out);
  if ((opt.from || opt.to) && (opt.from_s || opt.to_s)) throw InputError("cut: use --from/--to or --from-s/--to-s, not both");
  std::optional<std::int64_t> origin;  // first non-session utime, for the relative bounds
  const CopyResult r = copy_log(opt.in, opt.out, [&](const LogEvent& ev) {
    if (ev.channel == kSessionChannel) return true;  // every log starts with its session event
    const std::int64_t u = event_utime(ev);
    if (!origin) origin = u;
    std::int64_t lo = std::numeric_limits<std::int64_t>::min();
    std::int64_t hi = std::numeric_limits<std::int64_t>::max();
    if (opt.from) lo = *opt.from;
    if (opt.to) hi = *opt.to;
    if (opt.from_s) lo = *origin + static_cast<std::int64_t>(*opt.from_s * 1e6);
    if (opt.to_s) hi = *origin + static_cast<std::int64_t>(*opt.to_s * 1e6);
    return u >= lo && u < hi;
  });
  if (opt.json) {
    zimp::print_json(copy_json(r, opt.out));
  } else {
    std::cout << "kept " << r.events_out << " of " << r.events_in << " events in " << opt.out << "\n";
    print_damage_line("skipped ", r.damaged_bytes, r.damaged_range_count, r.damaged_ranges);
  }
  return kExitOk;
}

struct FilterOptions {
  std::string in, out, channels;
  bool invert = false;
  bool json = false;
};

int run_filter(const FilterOptions& opt) {
  check_distinct(opt.in, opt.out);
  std::regex re;
  try {
    re = std::regex(opt.channels, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw InputError("--channels: bad regular expression '" + opt.channels + "' (" + e.what() + ")");
  }
  std::unordered_map<std::string, bool> decided;  // regex per channel name, not per event
  const CopyResult r = copy_log(opt.in, opt.out, [&](const LogEvent& ev) {
    if (ev.channel == kSessionChannel) return true;
    const std::string name(ev.channel);
    auto it = decided.find(name);
    if (it == decided.end()) it = decided.emplace(name, std::regex_match(name, re) != opt.invert).first;
    return it->second;
  });
  if (opt.json) {
    zimp::print_json(copy_json(r, opt.out));
  } else {
    std::cout << "kept " << r.events_out << " of " << r.events_in << " events in " << opt.out << "\n";
    print_damage_line("skipped ", r.damaged_bytes, r.damaged_range_count, r.damaged_ranges);
  }
  return kExitOk;
}

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool json = false;
};

int run_merge(const MergeOptions& opt) {
  for (const auto& in : opt.inputs) check_distinct(in, opt.out);
  const CopyResult r = merge_logs(opt.inputs, opt.out);
  if (opt.json) {
    zimp::print_json(copy_json(r, opt.out));
  } else {
    std::cout << "merged " << r.events_out << " events from " << opt.inputs.size() << " logs into " << opt.out << "\n";
    print_damage_line("skipped ", r.damaged_bytes, r.damaged_range_count, r.damaged_ranges);
  }
  return kExitOk;
}

template <typename Options, typename Run>
void bind(CLI::App* sub, std::shared_ptr<Options> opt, int& exit_code, Run run) {
  sub->callback([opt, &exit_code, run] { exit_code = run(*opt); });
}

}  // namespace

void register_log_verbs(CLI::App& log, int& exit_code) {
  {
    auto opt = std::make_shared<InfoOptions>();
    CLI::App* sub = log.add_subcommand("info", "per-channel counts, rates, gaps, duration and damage of a log");
    sub->add_option("LOG", opt->path, "LCM log (.zst read transparently)")->required();
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_info);
  }
  {
    auto opt = std::make_shared<RepairOptions>();
    CLI::App* sub = log.add_subcommand("repair", "copy every intact event of a damaged log into a valid one");
    sub->add_option("IN", opt->in, "damaged LCM log")->required();
    sub->add_option("OUT", opt->out, "repaired log (compressed when it ends in .zst)")->required();
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_repair);
  }
  {
    auto opt = std::make_shared<VerifyOptions>();
    CLI::App* sub = log.add_subcommand("verify", "check a log's structure and its manifest's hash and counts (exit 1 if not)");
    sub->add_option("LOG", opt->path, "LCM log")->required();
    sub->add_option("--manifest", opt->manifest, "manifest JSON (default LOG.json)");
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_verify);
  }
  {
    auto opt = std::make_shared<CutOptions>();
    CLI::App* sub = log.add_subcommand("cut", "keep the events in a utime range [from, to) (session events always)");
    sub->add_option("IN", opt->in, "LCM log")->required();
    sub->add_option("OUT", opt->out, "output log")->required();
    sub->add_option("--from", opt->from, "first utime kept, microseconds (message utime, else receive time)");
    sub->add_option("--to", opt->to, "first utime dropped, microseconds");
    sub->add_option("--from-s", opt->from_s, "start, seconds after the first message's utime");
    sub->add_option("--to-s", opt->to_s, "end, seconds after the first message's utime");
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_cut);
  }
  {
    auto opt = std::make_shared<FilterOptions>();
    CLI::App* sub = log.add_subcommand("filter", "keep the channels whose whole name matches a regex (session events always)");
    sub->add_option("IN", opt->in, "LCM log")->required();
    sub->add_option("OUT", opt->out, "output log")->required();
    sub->add_option("--channels", opt->channels, "ECMAScript regex matched against the whole channel name")->required();
    sub->add_flag("--invert", opt->invert, "keep the channels that do NOT match");
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_filter);
  }
  {
    auto opt = std::make_shared<MergeOptions>();
    CLI::App* sub = log.add_subcommand("merge", "merge logs by message utime into one");
    sub->add_option("IN", opt->inputs, "LCM logs")->required();
    sub->add_option("--out,-o", opt->out, "output log")->required();
    sub->add_flag("--json", opt->json, "print one JSON document");
    bind(sub, opt, exit_code, run_merge);
  }
}

}  // namespace zimp::recorder
