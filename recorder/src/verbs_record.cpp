// zimp record: LCM bus to session log, until SIGINT/SIGTERM, --duration, or a full disk.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "verbs_internal.hpp"
#include "zimp/channels.hpp"
#include "zimp/recorder/recorder.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/stop_signals.hpp"

namespace zimp::recorder {
namespace {

struct RecordOptions {
  RecorderOptions rec;
  double duration_s = 0;
  double status_interval_s = 5;
  double split_mb = 0;
  bool json = false;
};

int run_record(RecordOptions opt) {
  const StopSignals signals;  // before the recorder's threads start: they inherit the mask
  auto rec = std::make_unique<Recorder>(opt.rec);  // a bad option: RecorderError, exit 2
  rec->start();
  for (const std::string& w : rec->warnings()) std::cerr << "zimp record: warning: " << w << "\n";
  std::cerr << "zimp record: session " << rec->session_id() << " on " << rec->lcm_url() << " -> " << opt.rec.output
            << " (Ctrl-C to stop)\n";

  const auto t0 = std::chrono::steady_clock::now();
  auto last_status = t0;
  std::string stopped_by = "duration";
  for (;;) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.duration_s > 0 && elapsed >= opt.duration_s) break;
    if (rec->failed()) {
      stopped_by = "error";
      break;
    }
    double wait = 0.2;
    if (opt.duration_s > 0) wait = std::min(wait, std::max(0.001, opt.duration_s - elapsed));
    if (const int sig = signals.wait(wait)) {
      stopped_by = sig == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    if (opt.status_interval_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_status).count() >= opt.status_interval_s) {
      std::cerr << "zimp record: " << format_status(rec->status()) << "\n";
      last_status = std::chrono::steady_clock::now();
    }
  }
  nlohmann::json manifest = rec->stop();
  manifest["stopped_by"] = stopped_by;
  const RecorderStatus s = rec->status();
  if (opt.json) {
    zimp::print_json(manifest);
  } else {
    std::cout << "recorded " << s.events << " events (" << s.bytes << " bytes) in " << s.pieces << " piece(s), "
              << s.drops << " dropped, " << s.gaps << " missing by seq; stopped by " << stopped_by << "\n";
    for (const auto& p : manifest["pieces"]) std::cout << "  " << p.value("path", std::string()) << "\n";
  }
  if (!s.error.empty()) {
    std::cerr << "zimp record: stopped: " << s.error << " (kept " << s.events << " events)\n";
    return zimp::kExitFailed;
  }
  return zimp::kExitOk;
}

}  // namespace

void register_record_verb(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RecordOptions>();
  RecorderOptions& r = opt->rec;
  r.status_channel = channel::kRecorderStatus;
  CLI::App* sub = app.add_subcommand("record", "record an LCM bus into a session log with a manifest (Ctrl-C to stop)");
  sub->add_option("--output,-o", r.output, "log path (pieces are STEM-000.EXT ... when splitting; .zst compresses)")->required();
  sub->add_option("--lcm-url", r.lcm_url, "LCM URL")->capture_default_str();
  sub->add_option("--channels", r.channel_regex, "ECMAScript regex matched against the whole channel name")->capture_default_str();
  sub->add_flag("--invert", r.invert, "record the channels that do NOT match --channels");
  sub->add_option("--split-size", r.split_bytes, "start a new piece past this size (e.g. 1GB, 500MB)")
      ->transform(CLI::AsSizeValue(true));
  sub->add_option("--split-duration", r.split_seconds, "start a new piece every this many seconds");
  sub->add_flag("--compress", r.compress, "zstd-compress each piece once closed");
  sub->add_option("--queue-memory", r.queue_bytes, "memory cap of the receive queue (e.g. 256MB)")
      ->transform(CLI::AsSizeValue(true))->capture_default_str();
  sub->add_option("--recv-buf-size", r.recv_buf_size, "socket receive buffer to ask the kernel for (udpm)")
      ->transform(CLI::AsSizeValue(true))->capture_default_str();
  sub->add_option("--disk-quota", r.disk_quota, "stop cleanly once the log reaches this size (e.g. 20GB)")
      ->transform(CLI::AsSizeValue(true));
  sub->add_option("--config", r.config_paths, "config file recorded in the ZIMP_SESSION event (repeatable)");
  sub->add_option("--note", r.note, "operator note for the ZIMP_SESSION event");
  sub->add_option("--scenario", r.scenario, "scenario name for the ZIMP_SESSION event");
  sub->add_option("--source", r.source, "sim, hardware, replay or unknown")->capture_default_str();
  sub->add_option("--session-id", r.session_id, "session id (default: UTC start time and pid)");
  sub->add_option("--duration", opt->duration_s, "stop after this many seconds (default: until SIGINT/SIGTERM)");
  sub->add_option("--status-interval", opt->status_interval_s, "seconds between status lines on stderr (0: none)")
      ->capture_default_str();
  sub->add_option("--status-channel", r.status_channel,
                  "channel of the status events for the operator's terminal, one a second (\"\": none)")
      ->capture_default_str();
  sub->add_flag("--json", opt->json, "print the session manifest as one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_record(*opt); });
}

}  // namespace zimp::recorder
