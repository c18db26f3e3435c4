#include "zimp/replay/harness.hpp"

#include <lcm/lcm-cpp.hpp>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/node_ready.hpp"
#include "zimp/common/stop_signals.hpp"

namespace zimp::replay {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kPoll = 0.02;             // s between looks at the nodes
constexpr double kFailureGrace = 1.0;      // s from SIGINT to SIGKILL for the others when a run fails
constexpr int kQuotedLines = 5;            // stderr lines a failure quotes

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// When each heartbeat channel was last heard on the bus (its own LCM instance and thread; the
// bytes are not decoded).
class BusWatch {
 public:
  BusWatch(const std::string& url, const std::vector<std::string>& channels) : lcm_(url) {
    if (!lcm_.good()) throw InputError("harness: cannot open LCM at '" + url + "'");
    for (const std::string& c : channels) lcm_.subscribeFunction(c, &BusWatch::on_message, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(50);
    });
  }
  ~BusWatch() {
    stop_ = true;
    thread_.join();
  }
  BusWatch(const BusWatch&) = delete;
  BusWatch& operator=(const BusWatch&) = delete;

  std::optional<Clock::time_point> last_heard(const std::string& channel) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = last_.find(channel);
    return it == last_.end() ? std::nullopt : std::optional<Clock::time_point>(it->second);
  }

 private:
  // A plain function with the object as context, as CheckedSubscription subscribes: LCM's
  // member-function subscription trips UBSan's vptr check in its own header (lcm 1.3.1).
  static void on_message(const lcm::ReceiveBuffer*, const std::string& channel, BusWatch* self) {
    std::lock_guard<std::mutex> lock(self->mutex_);
    self->last_[channel] = Clock::now();
  }

  lcm::LCM lcm_;
  mutable std::mutex mutex_;
  std::map<std::string, Clock::time_point> last_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

std::string with_stderr(const Process& p, const std::string& what) {
  const std::string lines = p.last_stderr_lines(kQuotedLines);
  std::ostringstream s;
  s << p.name() << ": " << what << "\n  last lines of " << p.spec().stderr_path << ":";
  if (lines.empty()) {
    s << " (none)";
  } else {
    std::istringstream in(lines);
    for (std::string l; std::getline(in, l);) s << "\n    " << l;
  }
  return s.str();
}

const char* describe_state(char state) {
  switch (state) {
    case 'T': return "stopped";
    case 't': return "stopped by a debugger";
    case 'D': return "in uninterruptible sleep";
    case 'Z': return "a zombie";
    case 'R': return "running";
    case 'S': return "sleeping";
    default: return "unknown";
  }
}

}  // namespace

HarnessResult run_harness(const HarnessOptions& o) {
  make_directories(o.out_dir);
  const StopSignals signals;
  std::optional<LcmPortReservation> port;  // ours until the run returns: parallel runs never hear each other
  if (o.lcm_url.empty()) port.emplace(LcmPortReservation::reserve());
  recorder::RecorderOptions ro = o.recorder;
  ro.lcm_url = port ? port->url() : o.lcm_url;

  const auto wall_start = Clock::now();
  recorder::Recorder rec(ro);
  rec.start();  // subscribes and writes ZIMP_SESSION first
  HarnessResult r;
  r.lcm_url = rec.lcm_url();
  std::vector<std::string> heartbeats;
  for (const NodeSpec& n : o.nodes) {
    if (!n.heartbeat_channel.empty()) heartbeats.push_back(n.heartbeat_channel);
  }
  std::optional<BusWatch> watch;
  std::vector<Process> procs;
  procs.reserve(o.nodes.size());
  for (const NodeSpec& n : o.nodes) {
    NodeRecord rec_n{n.name, n.argv, -1, o.out_dir + "/" + n.name + ".out", o.out_dir + "/" + n.name + ".err", std::nullopt};
    rec_n.argv.push_back("--lcm-url");
    rec_n.argv.push_back(r.lcm_url);
    r.nodes.push_back(std::move(rec_n));
  }

  // Looks at every started node once: "" while the run goes on, else why it failed; `finished`
  // when the finishing node has ended well.
  std::optional<Clock::time_point> all_up;  // every heartbeat heard once
  Clock::time_point all_started{};
  bool finished = false;
  auto look = [&]() -> std::string {
    for (std::size_t i = 0; i < procs.size(); ++i) {
      if (const std::optional<ExitStatus> st = procs[i].poll()) {
        if (o.nodes[i].finishes_run && st->ok()) {
          finished = true;
          continue;
        }
        if (finished) continue;  // stopping after the end
        return with_stderr(procs[i], st->describe() + (st->ok() ? " before the end of the run" : ""));
      }
    }
    if (finished) return "";
    if (const int sig = signals.wait(0)) return std::string("harness: interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM");
    if (seconds_since(wall_start) > o.time_limit_s) {
      return "harness: the run is still going after its time limit of " + std::to_string(o.time_limit_s) + " s";
    }
    if (procs.size() < o.nodes.size() || !watch) return "";
    // Hangs: once every heartbeat has been heard, the node silent longest past stall_timeout_s.
    if (!all_up) {
      bool up = true;
      for (const std::string& c : heartbeats) up = up && watch->last_heard(c).has_value();
      if (up) all_up = Clock::now();
      if (!up && seconds_since(all_started) > o.startup_timeout_s) {
        for (std::size_t i = 0; i < procs.size(); ++i) {
          const std::string& c = o.nodes[i].heartbeat_channel;
          if (!c.empty() && !watch->last_heard(c)) {
            procs[i].signal(SIGKILL);
            return with_stderr(procs[i], "never published " + c + " in " + format_seconds(o.startup_timeout_s) + "; killed");
          }
        }
      }
      return "";
    }
    std::optional<std::size_t> hung;
    double longest = 0.0;
    for (std::size_t i = 0; i < procs.size(); ++i) {
      const std::string& c = o.nodes[i].heartbeat_channel;
      if (c.empty()) continue;
      const double silent = seconds_since(std::max(*watch->last_heard(c), *all_up));
      if (silent > o.stall_timeout_s && silent > longest) {
        hung = i;
        longest = silent;
      }
    }
    if (!hung) return "";
    Process& p = procs[*hung];
    std::ostringstream what;
    what.precision(2);
    what << std::fixed << "hung: no " << o.nodes[*hung].heartbeat_channel << " for " << longest << " s (process "
         << describe_state(p.kernel_state()) << "); killed";
    p.signal(SIGKILL);
    return with_stderr(p, what.str());
  };
  auto watch_for = [&](double seconds) -> std::string {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    do {
      const std::string failure = look();
      if (!failure.empty() || finished) return failure;
      std::this_thread::sleep_for(std::chrono::duration<double>(kPoll));
    } while (Clock::now() < until);
    return "";
  };

  // A node that says when it is subscribed: watched until it does, named when it never does.
  auto watch_until_ready = [&](std::size_t i) -> std::string {
    const auto until = Clock::now() + std::chrono::duration<double>(o.startup_timeout_s);
    while (!output_says_ready(r.nodes[i].stdout_path)) {
      if (std::string failure = look(); !failure.empty() || finished) return failure;
      if (Clock::now() > until) {
        procs[i].signal(SIGKILL);
        return with_stderr(procs[i], "never said it was ready in " + format_seconds(o.startup_timeout_s) + "; killed");
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(kPoll));
    }
    return "";
  };

  auto stop_all = [&](double grace_s) {
    for (std::size_t i = procs.size(); i-- > 0;) r.nodes[i].status = procs[i].stop(std::max(grace_s, o.nodes[i].stop_grace_s));
    watch.reset();
    rec.stop();  // flushes and closes the log with its manifest
    r.recorder = rec.status();
    r.wall_time_s = seconds_since(wall_start);
  };
  try {
    watch.emplace(ro.lcm_url, heartbeats);
    for (std::size_t i = 0; i < o.nodes.size() && r.failure.empty(); ++i) {
      ProcessSpec spec{o.nodes[i].name, r.nodes[i].argv, r.nodes[i].stdout_path, r.nodes[i].stderr_path};
      if (o.nodes[i].stops_in_order) {
        spec.parent_death_signal = SIGINT;
        spec.own_process_group = true;
      }
      procs.push_back(Process::start(spec));
      r.nodes[i].pid = procs.back().pid();
      if (i + 1 == o.nodes.size()) all_started = Clock::now();
      r.failure = o.nodes[i].says_ready ? watch_until_ready(i) : watch_for(o.nodes[i].settle_s);
    }
    if (r.failure.empty() && !finished && o.on_started) o.on_started(r.nodes);
    while (r.failure.empty() && !finished) r.failure = watch_for(o.time_limit_s);
    if (r.failure.empty()) std::this_thread::sleep_for(std::chrono::duration<double>(o.drain_s));
  } catch (...) {
    stop_all(kFailureGrace);
    throw;
  }
  stop_all(r.failure.empty() ? o.stop_grace_s : kFailureGrace);
  return r;
}

}  // namespace zimp::replay
