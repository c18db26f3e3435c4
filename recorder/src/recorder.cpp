#include "zimp/recorder/recorder.hpp"

#include <lcm/lcm.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>
#include <unordered_map>

#include "message_queue.hpp"
#include "piece_finisher.hpp"
#include "session_event.hpp"
#include "socket_drops.hpp"
#include "zimp/recorder/byte_stream.hpp"
#include "zimp/recorder/log_stats.hpp"
#include "zimp/recorder/log_tools.hpp"
#include "zimp/recorder/log_writer.hpp"
#include "zimp/channels.hpp"
#include "zimp/event_t.hpp"

namespace zimp::recorder {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string utc_text(std::int64_t utime) {
  const std::time_t t = static_cast<std::time_t>(utime / 1'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<long long>((utime % 1'000'000 + 1'000'000) % 1'000'000));
  return buf;
}

std::string generated_session_id(std::int64_t utime) {
  std::string t = utc_text(utime).substr(0, 19);
  for (char& c : t) {
    if (c == ':') c = '-';
  }
  return t + "Z-" + std::to_string(::getpid());
}

std::uint64_t read_rmem_max() {
  std::ifstream in("/proc/sys/net/core/rmem_max");
  std::uint64_t v = 0;
  in >> v;
  return v;
}

// The piece path for index i: OUTPUT itself without splitting, else STEM-III.EXT.
std::string piece_path(const std::string& output, bool split, int i) {
  if (!split) return output;
  const std::filesystem::path p(output);
  char idx[16];
  std::snprintf(idx, sizeof idx, "-%03d", i);
  return (p.parent_path() / (p.stem().string() + idx + p.extension().string())).string();
}

}  // namespace

struct Recorder::Impl {
  RecorderOptions opt;
  std::regex channel_re;
  std::vector<ConfigText> configs;
  std::string session_id;
  std::string url;
  std::vector<std::string> warnings;
  bool split = false;

  MessageQueue queue;
  lcm_t* lcm = nullptr;
  lcm_t* status_lcm = nullptr;  // the writer thread's own, for the status events
  Clock::time_point last_status_event{};
  std::int64_t status_seq = 0;
  std::thread receiver;
  std::thread writer;
  std::atomic<bool> stop_receiving{false};
  std::atomic<bool> stop_writing{false};
  std::atomic<bool> failed{false};
  bool started = false;
  bool stopped = false;
  nlohmann::json manifest;

  // Owned by the writer thread while it runs.
  std::unique_ptr<LogWriter> piece;
  LogStats piece_stats;
  int piece_index = -1;
  std::int64_t piece_start_utime = 0;
  std::int64_t session_start_utime = 0;
  Clock::time_point started_at;
  LogStats session_stats;
  std::uint64_t bytes_before_piece = 0;  // log bytes of the closed pieces
  std::unique_ptr<PieceFinisher> finisher;

  mutable std::mutex status_mutex;
  RecorderStatus status;  // snapshot the writer publishes once per batch

  explicit Impl(RecorderOptions o) : opt(std::move(o)), queue(opt.queue_bytes) {}

  // --- receive thread: copy and enqueue, nothing else -----------------------------------------
  std::unordered_map<std::string, bool> selected;
  bool wanted(const char* channel) {
    auto it = selected.find(channel);
    if (it == selected.end()) it = selected.emplace(channel, std::regex_match(channel, channel_re) != opt.invert).first;
    return it->second;
  }
  static void on_message(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (!self->wanted(channel)) return;
    const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
    self->queue.push(QueuedMessage{rbuf->recv_utime, channel, std::vector<std::uint8_t>(p, p + rbuf->data_size)});
  }
  void receive_loop() {
    while (!stop_receiving.load()) {
      if (lcm_handle_timeout(lcm, 100) < 0) {
        set_error("lcm: receive failed on " + url);
        return;
      }
    }
  }

  // --- writer thread ---------------------------------------------------------------------------
  void set_error(const std::string& e) {
    {
      std::lock_guard lock(status_mutex);
      if (status.error.empty()) status.error = e;
    }
    failed = true;
    stop_receiving = true;
  }

  void open_piece(std::int64_t utime) {
    ++piece_index;
    const std::string path = piece_path(opt.output, split, piece_index);
    piece = std::make_unique<LogWriter>(path, false);
    piece_stats = LogStats{};
    piece_start_utime = utime;
    const session_t s = make_session_event(opt, session_id, configs, piece_index, utime);
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(s.getEncodedSize()));
    s.encode(buf.data(), 0, static_cast<int>(buf.size()));
    write_event(utime, kSessionChannel, buf.data(), buf.size());
    piece->flush();
  }

  void write_event(std::int64_t utime, const std::string& channel, const std::uint8_t* data, std::size_t size) {
    const std::uint64_t total = bytes_before_piece + piece->bytes();
    if (opt.disk_quota > 0 && total + size + channel.size() + 28 > opt.disk_quota) {
      throw DiskFullError(piece->path() + ": disk quota of " + std::to_string(opt.disk_quota) + " bytes reached");
    }
    piece->write(utime, channel, data, size);
    piece_stats.add(channel, utime, data, size);
    session_stats.add(channel, utime, data, size);
  }

  void close_piece(const std::string& closed_by) {
    if (!piece) return;
    std::string error;
    try {
      piece->close();
    } catch (const LogError& e) {
      error = e.what();
    }
    bytes_before_piece += piece->bytes();
    nlohmann::json m = piece_manifest(closed_by);
    if (!error.empty()) m["error"] = error;
    finisher->finish(piece->path(), opt.compress, std::move(m));
    piece.reset();
  }

  nlohmann::json common_fields() const {
    return {{"format", "zimp-log-manifest/1"},
            {"session_id", session_id},
            {"note", opt.note},
            {"scenario", opt.scenario},
            {"source", opt.source},
            {"recorder",
             {{"lcm_url", url},
              {"channel_regex", opt.channel_regex},
              {"invert", opt.invert},
              {"queue_bytes_cap", opt.queue_bytes},
              {"recv_buf_size", opt.recv_buf_size},
              {"rmem_max", read_rmem_max()},
              {"build", recorder_build().version + " " + recorder_build().git_commit}}}};
  }

  static void put_stats(nlohmann::json& m, const LogStats& stats, std::int64_t start, std::int64_t end) {
    m["start_utc"] = utc_text(start);
    m["end_utc"] = utc_text(end);
    m["start_timestamp_us"] = start;
    m["end_timestamp_us"] = end;
    m["duration_s"] = static_cast<double>(end - start) * 1e-6;
    m["events"] = stats.events();
    m["channels"] = stats.channels_json();
    m["gaps"] = stats.total_gaps();
    m["drops"] = stats.total_drops();
  }

  nlohmann::json socket_drops_json() const {
    return kernel_drops ? nlohmann::json(*kernel_drops) : nlohmann::json(nullptr);
  }

  nlohmann::json piece_manifest(const std::string& closed_by) const {
    nlohmann::json m = common_fields();
    m["piece"] = piece_index;
    m["file"] = std::filesystem::path(piece->path()).filename().string();
    m["bytes"] = piece->bytes();
    m["closed_by"] = closed_by;
    put_stats(m, piece_stats, piece_start_utime, wall_utime());
    m["socket_drops"] = socket_drops_json();  // kernel drops so far in the session (all channels)
    nlohmann::json configs_json = nlohmann::json::array();
    for (const ConfigText& c : configs) configs_json.push_back({{"name", c.name}, {"sha256", c.sha256}});
    m["configs"] = configs_json;
    return m;
  }

  std::optional<int> port;
  Clock::time_point last_socket_check{};
  std::optional<std::uint64_t> kernel_drops;

  void publish_status(std::uint64_t queued) {
    if (port && Clock::now() - last_socket_check >= std::chrono::seconds(1)) {
      if (auto d = socket_drops(*port)) kernel_drops = d;
      last_socket_check = Clock::now();
    }
    std::lock_guard lock(status_mutex);
    status.socket_drops = kernel_drops;
    status.elapsed_s = std::chrono::duration<double>(Clock::now() - started_at).count();
    status.events = session_stats.events();
    status.bytes = bytes_before_piece + (piece ? piece->bytes() : 0);
    status.drops = session_stats.total_drops();
    status.gaps = session_stats.total_gaps();
    status.queue_bytes = queued;
    status.queue_peak_bytes = queue.peak_bytes();
    status.pieces = piece_index + 1;
  }

  // The status as an event on the bus every status_period_s (and once more at the end), from
  // the writer thread: what it says is what the log holds.
  void publish_status_event(bool final) {
    if (status_lcm == nullptr) return;
    const Clock::time_point now = Clock::now();
    if (!final && now - last_status_event < std::chrono::duration<double>(opt.status_period_s)) return;
    last_status_event = now;
    RecorderStatus snapshot;
    {
      std::lock_guard lock(status_mutex);
      snapshot = status;
    }
    event_t e{};
    e.utime = wall_utime();
    e.seq = status_seq++;
    e.source = "zimp-record";
    e.kind = snapshot.error.empty() ? "recorder_status" : "recorder_stopped";
    e.text = format_status_short(snapshot);
    e.value = static_cast<double>(snapshot.bytes);
    e.n_inputs = 0;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(e.getEncodedSize()));
    e.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm_publish(status_lcm, opt.status_channel.c_str(), buf.data(), static_cast<unsigned int>(buf.size()));
  }

  bool piece_is_full(std::int64_t utime) const {
    if (opt.split_bytes > 0 && piece->bytes() >= opt.split_bytes) return true;
    return opt.split_seconds > 0 && static_cast<double>(utime - piece_start_utime) * 1e-6 >= opt.split_seconds;
  }

  void write_loop() {
    std::deque<QueuedMessage> batch;
    std::map<std::string, std::uint64_t> drops;
    auto last_sync = Clock::now();
    try {
      for (;;) {
        const bool last_round = stop_writing.load();  // drain once more after the receiver stopped
        queue.take(batch, drops, std::chrono::milliseconds(20));
        for (const auto& [channel, n] : drops) {
          piece_stats.add_drops(channel, n);
          session_stats.add_drops(channel, n);
        }
        drops.clear();
        for (const QueuedMessage& m : batch) {
          if (piece_is_full(m.recv_utime)) {
            close_piece(opt.split_bytes > 0 && piece->bytes() >= opt.split_bytes ? "split_size" : "split_duration");
            open_piece(m.recv_utime);
          }
          write_event(m.recv_utime, m.channel, m.data.data(), m.data.size());
        }
        batch.clear();
        // To the kernel after every batch (a kill -9 then loses only what is still queued);
        // to the disk every sync_interval_s (power loss).
        piece->flush();
        if (std::chrono::duration<double>(Clock::now() - last_sync).count() >= opt.sync_interval_s) {
          piece->sync();
          last_sync = Clock::now();
        }
        publish_status(queue.bytes());
        publish_status_event(false);
        if (last_round) break;
      }
      last_socket_check = {};
      publish_status(queue.bytes());
      close_piece("stop");
    } catch (const LogError& e) {  // disk full, quota, I/O error: keep what was written
      set_error(e.what());
      close_piece(std::string("error: ") + e.what());
    }
    last_socket_check = {};
    publish_status(queue.bytes());
    publish_status_event(true);
  }
};

Recorder::Recorder(RecorderOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& d = *impl_;
  if (d.opt.output.empty()) throw RecorderError("output: a log path is required");
  if (has_zst_suffix(d.opt.output)) {  // run.lcmlog.zst means: write run.lcmlog, then compress it
    d.opt.output.resize(d.opt.output.size() - 4);
    d.opt.compress = true;
  }
  try {
    d.channel_re = std::regex(d.opt.channel_regex, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw RecorderError("channels: bad regular expression '" + d.opt.channel_regex + "' (" + e.what() + ")");
  }
  if (d.opt.queue_bytes < (1u << 20)) throw RecorderError("queue_bytes: must be at least 1 MiB");
  if (d.opt.split_seconds < 0) throw RecorderError("split_seconds: must be >= 0");
  if (d.opt.sync_interval_s <= 0) throw RecorderError("sync_interval_s: must be > 0");
  if (!d.opt.status_channel.empty() && !(d.opt.status_period_s > 0)) throw RecorderError("status_period_s: must be > 0");
  parse_source(d.opt.source);
  d.configs = read_configs(d.opt.config_paths);
  d.split = d.opt.split_bytes > 0 || d.opt.split_seconds > 0;
  const std::filesystem::path dir = std::filesystem::path(d.opt.output).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) throw RecorderError(dir.string() + ": no such directory");

  d.url = d.opt.lcm_url;
  d.port = udpm_port(d.url);
  if (d.url.rfind("udpm://", 0) == 0 && d.url.find("recv_buf_size=") == std::string::npos && d.opt.recv_buf_size > 0) {
    d.url += (d.url.find('?') == std::string::npos ? "?" : "&") + std::string("recv_buf_size=") + std::to_string(d.opt.recv_buf_size);
    const std::uint64_t rmem_max = read_rmem_max();
    if (rmem_max > 0 && rmem_max < d.opt.recv_buf_size) {
      d.warnings.push_back("net.core.rmem_max is " + std::to_string(rmem_max) + " bytes, so the kernel caps recv_buf_size=" +
                           std::to_string(d.opt.recv_buf_size) + " (raise it: sysctl -w net.core.rmem_max=" +
                           std::to_string(d.opt.recv_buf_size) + ")");
    }
  }
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception&) {  // a destructor must not throw
  }
}

void Recorder::start() {
  Impl& d = *impl_;
  if (d.started) throw RecorderError("recorder already started");
  if (!d.url.empty()) {
    d.lcm = lcm_create(d.url.c_str());
    if (!d.lcm) throw RecorderError("lcm_url: cannot open '" + d.url + "'");
    lcm_subscription_t* sub = lcm_subscribe(d.lcm, ".*", &Impl::on_message, &d);
    // The recorder's own queue is the bounded one; LCM's per-subscription limit (30) would drop.
    lcm_subscription_set_queue_capacity(sub, 0);
    if (!d.opt.status_channel.empty()) {
      d.status_lcm = lcm_create(d.url.c_str());
      if (!d.status_lcm) {
        lcm_destroy(d.lcm);
        d.lcm = nullptr;
        throw RecorderError("lcm_url: cannot open '" + d.url + "' to publish the status");
      }
    }
  }
  d.session_start_utime = wall_utime();
  d.session_id = d.opt.session_id.empty() ? generated_session_id(d.session_start_utime) : d.opt.session_id;
  d.started_at = Clock::now();
  d.finisher = std::make_unique<PieceFinisher>();
  try {
    d.open_piece(d.session_start_utime);
  } catch (const LogError& e) {
    if (d.lcm) lcm_destroy(d.lcm);
    if (d.status_lcm) lcm_destroy(d.status_lcm);
    d.lcm = nullptr;
    d.status_lcm = nullptr;
    throw RecorderError(e.what());
  }
  d.started = true;
  if (d.lcm) d.receiver = std::thread([&d] { d.receive_loop(); });
  d.writer = std::thread([&d] { d.write_loop(); });
}

void Recorder::record(const std::string& channel, const void* data, std::size_t size) {
  Impl& d = *impl_;
  if (!d.started || d.stopped) throw RecorderError("record: the recorder is not running");
  if (!d.wanted(channel.c_str())) return;
  const auto* p = static_cast<const std::uint8_t*>(data);
  d.queue.push_waiting(QueuedMessage{wall_utime(), channel, std::vector<std::uint8_t>(p, p + size)});
}

nlohmann::json Recorder::stop() {
  Impl& d = *impl_;
  if (!d.started || d.stopped) return d.manifest;
  d.stopped = true;
  d.stop_receiving = true;
  if (d.receiver.joinable()) d.receiver.join();
  d.stop_writing = true;
  d.queue.wake();
  d.writer.join();
  if (d.lcm) lcm_destroy(d.lcm);
  if (d.status_lcm) lcm_destroy(d.status_lcm);
  d.lcm = nullptr;
  d.status_lcm = nullptr;
  std::vector<nlohmann::json> pieces = d.finisher->wait_all();

  nlohmann::json m = d.common_fields();
  Impl::put_stats(m, d.session_stats, d.session_start_utime, wall_utime());
  m["pieces"] = pieces;
  m["warnings"] = d.warnings;
  const RecorderStatus s = status();
  m["queue_peak_bytes"] = s.queue_peak_bytes;
  m["socket_drops"] = d.socket_drops_json();
  m["bytes"] = s.bytes;
  m["error"] = s.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.error);
  d.manifest = m;
  return m;
}

RecorderStatus Recorder::status() const {
  std::lock_guard lock(impl_->status_mutex);
  return impl_->status;
}

bool Recorder::failed() const { return impl_->failed.load(); }
const std::vector<std::string>& Recorder::warnings() const { return impl_->warnings; }
const std::string& Recorder::session_id() const { return impl_->session_id; }
std::string Recorder::lcm_url() const { return impl_->url; }

std::string format_status(const RecorderStatus& s) {
  char buf[256];
  const std::string kernel = s.socket_drops ? std::to_string(*s.socket_drops) : std::string("?");
  std::snprintf(buf, sizeof buf, "%.1f s  %llu events  %.1f MB  %llu dropped  %llu missing by seq  %s kernel drops  queue %.1f MB (peak %.1f)%s%s",
                s.elapsed_s, static_cast<unsigned long long>(s.events), static_cast<double>(s.bytes) / 1e6,
                static_cast<unsigned long long>(s.drops), static_cast<unsigned long long>(s.gaps), kernel.c_str(),
                static_cast<double>(s.queue_bytes) / 1e6, static_cast<double>(s.queue_peak_bytes) / 1e6,
                s.error.empty() ? "" : "  STOPPED: ", s.error.c_str());
  return buf;
}

std::string format_status_short(const RecorderStatus& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%llu events, %.1f MB, %llu dropped, %llu missing", static_cast<unsigned long long>(s.events),
                static_cast<double>(s.bytes) / 1e6, static_cast<unsigned long long>(s.drops), static_cast<unsigned long long>(s.gaps));
  return s.error.empty() ? std::string(buf) : std::string(buf) + ", STOPPED: " + s.error;
}

}  // namespace zimp::recorder
