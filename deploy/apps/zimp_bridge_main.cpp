// zimp-bridge: the process between the LCM bus and the robot (deploy/README.md). A fixed-rate
// loop at the robot's control period: take the robot link's latest state and the bus's latest
// ALIENGO_COMMAND, run one bridge_tick (state estimator, safety supervisor), publish the
// estimated ALIENGO_STATE and the supervisor's events, send the supervisor's command to the robot.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "zimp/channels.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/deploy/bridge.hpp"
#include "zimp/deploy/bridge_replay.hpp"
#include "zimp/deploy/loop_timing.hpp"
#include "zimp/deploy/robot_link.hpp"
#include "zimp/deploy/unitree_low_level.hpp"
#ifdef ZIMP_HAVE_UNITREE_SDK
#include "zimp/deploy/unitree_link.hpp"
#endif
#include "zimp/replay/replay.hpp"
#include "zimp/replay/session.hpp"

namespace {

// Signals received (SIGINT, SIGTERM): with a stop that lies the robot down, the first one starts
// it and a later one ends the loop at once. Lock-free, so counting in the handler is safe.
std::atomic<int> g_signals{0};
static_assert(std::atomic<int>::is_always_lock_free);
void on_signal(int) { g_signals.fetch_add(1); }

using namespace zimp;
using namespace zimp::deploy;

// SCHED_FIFO and locked memory where this user may have them; a warning otherwise (the loop
// runs, with the jitter it measures).
void try_realtime(bool quiet) {
  std::string missing;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) missing += std::string(" mlockall (") + std::strerror(errno) + ")";
  sched_param sp{};
  sp.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) missing += std::string(" SCHED_FIFO (") + std::strerror(errno) + ")";
  if (!missing.empty() && !quiet) {
    std::cerr << "zimp-bridge: warning: running without" << missing << ": the loop's jitter is the scheduler's\n";
  }
}

// The bus side: the controller's latest command (a non-finite one is kept until the supervisor
// has seen it: a good one right after must not hide it) and the operator's e-stop.
class Bus {
 public:
  explicit Bus(lcm::LCM& lcm)
      : lcm_(lcm),
        commands_(lcm, channel::kAliengoCommand,
                  [this](const lcm::ReceiveBuffer&, const aliengo_command_t& c) {
                    if (!have_command_ || command_finite(command_)) command_ = c;
                    have_command_ = true;
                    command_received_us_ = now_us_;
                  }),
        teleop_(lcm, channel::kTeleop, [this](const lcm::ReceiveBuffer&, const teleop_t& t) {
          if (t.command == teleop_t::COMMAND_ESTOP) estop_ = true;
        }) {}

  void poll(int64_t now_us) {
    now_us_ = now_us;
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  const aliengo_command_t* command() const { return have_command_ ? &command_ : nullptr; }
  int64_t command_received_us() const { return command_received_us_; }
  bool estop() const { return estop_; }
  void press_estop() { estop_ = true; }

 private:
  lcm::LCM& lcm_;
  CheckedSubscription<aliengo_command_t> commands_;
  CheckedSubscription<teleop_t> teleop_;
  aliengo_command_t command_;
  bool have_command_ = false;
  int64_t command_received_us_ = 0;
  int64_t now_us_ = 0;
  bool estop_ = false;
};

// An 'e' (then Enter) on the operator's terminal is an e-stop.
bool keyboard_estop() {
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, 0) <= 0 || (fd.revents & POLLIN) == 0) return false;
  char buf[64];
  const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
  for (ssize_t i = 0; i < n; ++i) {
    if (buf[i] == 'e' || buf[i] == 'E') return true;
  }
  return false;
}

std::string describe_timing(const LoopTimingSummary& t) {
  std::ostringstream s;
  s << t.ticks << " ticks, period jitter p50 " << t.jitter_p50_us << " us, p99 " << t.jitter_p99_us << " us, max "
    << t.jitter_max_us << " us, " << t.overruns << " overruns";
  return s.str();
}

// What the tick had in hand and sent (bridge_tick_t): zimp-bridge --replay rebuilds its input
// from this and the states and command it names.
bridge_tick_t tick_record(int64_t tick, const BridgeInput& in, const std::vector<aliengo_state_t>& arrived,
                          const aliengo_command_t& sent, int loop_events) {
  bridge_tick_t r;
  r.utime = in.now_us;
  r.seq = tick;
  r.n_arrived = static_cast<int32_t>(arrived.size());
  for (const aliengo_state_t& m : arrived) r.arrived_seq.push_back(m.seq);
  r.robot_seq = in.robot != nullptr ? in.robot->seq : -1;
  r.robot_received_us = in.robot_received_us;
  r.command_seq = in.command != nullptr ? in.command->seq : -1;
  r.command_utime = in.command != nullptr ? in.command->utime : 0;
  r.command_received_us = in.command_received_us;
  r.estop = in.estop;
  r.loop_events = loop_events;
  r.sent = sent;
  auto add = [&](const char* ch, int64_t seq, int64_t utime) {
    input_ref_t ref;
    ref.channel = ch;
    ref.seq = seq;
    ref.utime = utime;
    r.inputs.push_back(ref);
  };
  if (in.robot != nullptr) add(channel::kRobotState, in.robot->seq, in.robot->utime);
  if (in.command != nullptr) add(channel::kAliengoCommand, in.command->seq, in.command->utime);
  r.n_inputs = static_cast<int32_t>(r.inputs.size());
  return r;
}

struct RunSummary {
  LoopTimingSummary timing;
  std::string end;
  std::string stop;   // why the bridge brought the robot down itself ("" when it did not)
  std::string fault;  // the supervisor's fault before that stop ("estop" from the stop is not one)
  SupervisorMode mode = SupervisorMode::Waiting;
  int64_t states_published = 0, commands_passed = 0, values_clamped = 0;
  double max_command_age_active_s = 0;  // the longest a passed command had been waiting
};

// How the loop ends besides its link ending. With lie_down_on_stop (always on the Unitree link: a
// robot must not be dropped standing; --lie-down-on-stop on the sim link), a signal or the end of
// --stop-after presses the e-stop (recorded as the tick's e-stop, so a replay agrees) and the loop
// ends once the supervisor has the robot down, or at once on a later signal; without it, a signal
// or --stop-after ends the loop at once.
struct StopRule {
  bool lie_down_on_stop = false;
  std::optional<int64_t> stop_after_us;  // bridge clock
};

RunSummary run(const BridgeParams& params, RobotLink& link, lcm::LCM& bus_lcm, Bus& bus, bool keyboard, const StopRule& stop) {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::microseconds(static_cast<int64_t>(std::llround(params.robot.control_period_s * 1e6)));
  const double period_us = static_cast<double>(period.count());
  BridgeState state;
  LoopTiming timing(period_us);
  RunSummary r;
  const auto t0 = clock::now();
  auto next = t0;
  auto last_wake = t0;
  int64_t next_report_us = 10'000'000;
  int64_t robot_seq = 0;
  aliengo_state_t latest{};
  std::string fault_before_stop;
  int signals_at_stop = 0;
  for (int64_t tick = 0;; ++tick) {
    const int signals = g_signals.load();
    if (!r.stop.empty() && signals > signals_at_stop) {
      r.end = r.stop + ", then a second signal: ended before the robot was down";
      break;
    }
    const auto wake = clock::now();
    if (tick > 0) timing.period(std::chrono::duration<double, std::micro>(wake - last_wake).count());
    last_wake = wake;
    const int64_t now_us = std::chrono::duration_cast<std::chrono::microseconds>(wake - t0).count();
    link.poll(now_us);
    bus.poll(now_us);
    if (auto end = link.ended()) {
      r.end = *end;
      break;
    }
    if (keyboard && keyboard_estop()) bus.press_estop();
    if (r.stop.empty() && (signals > 0 || (stop.stop_after_us && now_us >= *stop.stop_after_us))) {
      r.stop = signals > 0 ? "stopped by a signal" : "--stop-after reached";
      if (!stop.lie_down_on_stop) {
        r.end = r.stop;
        break;
      }
      fault_before_stop = state.supervisor.fault;
      signals_at_stop = signals;
      bus.press_estop();
      std::cerr << "zimp-bridge: " << r.stop << ": e-stop, the robot is brought down (a second signal ends at once)\n";
    }
    if (!r.stop.empty() && state.supervisor.mode == SupervisorMode::Down) {
      r.end = r.stop + ", robot down";
      break;
    }
    BridgeInput in;
    in.now_us = now_us;
    // The link's states numbered as they arrive (ZIMP_ROBOT_STATE seq): a link's own seqs need not
    // be unique (a robot restarted, a test's injected copies), the replay's must.
    std::vector<aliengo_state_t> arrived = link.take_arrived();
    for (aliengo_state_t& m : arrived) m.seq = robot_seq++;
    if (!arrived.empty()) latest = arrived.back();
    in.robot = link.latest_state() != nullptr ? &latest : nullptr;
    in.robot_received_us = link.latest_state_received_us();
    in.arrived = &arrived;
    in.command = bus.command();
    in.command_received_us = bus.command_received_us();
    in.estop = bus.estop();
    BridgeOutput out = bridge_tick(params, state, in);
    link.send(out.command);
    for (const aliengo_state_t& m : arrived) bus_lcm.publish(channel::kRobotState, &m);  // what the tick was given
    for (const aliengo_state_t& m : out.states) bus_lcm.publish(channel::kAliengoState, &m);
    r.states_published += static_cast<int64_t>(out.states.size());
    for (const event_t& e : out.events) {
      bus_lcm.publish(channel::kEvent, &e);
      std::cerr << "zimp-bridge: " << e.kind << ": " << e.text << "\n";
    }
    if (out.mode == SupervisorMode::Active && in.command != nullptr) {
      r.max_command_age_active_s =
          std::max(r.max_command_age_active_s, static_cast<double>(now_us - in.command_received_us) * 1e-6);
    }
    const bool report = now_us >= next_report_us;
    const bridge_tick_t record = tick_record(tick, in, arrived, out.command, report ? 1 : 0);
    bus_lcm.publish(channel::kBridgeTick, &record);
    if (report) {  // loop timing on the bus, every 10 s
      next_report_us += 10'000'000;
      const LoopTimingSummary t = timing.summary();
      const event_t e = bridge_event(state, in.robot ? in.robot->utime : now_us, "loop_timing", describe_timing(t), t.jitter_p99_us);
      bus_lcm.publish(channel::kEvent, &e);
      std::cerr << "zimp-bridge: " << static_cast<double>(now_us) * 1e-6 << " s, supervisor " << to_string(out.mode) << ", "
                << e.text << "\n";  // progress on a long run
    }
    next += period;
    if (clock::now() > next) timing.overrun();
    if (clock::now() > next + 10 * period) next = clock::now();  // far behind: do not try to catch up
    std::this_thread::sleep_until(next);
  }
  r.timing = timing.summary();
  r.fault = r.stop.empty() || !stop.lie_down_on_stop ? state.supervisor.fault : fault_before_stop;
  r.mode = state.supervisor.mode;
  r.commands_passed = state.supervisor.commands_passed;
  r.values_clamped = state.supervisor.values_clamped;
  const event_t e = bridge_event(state, link.latest_state() ? link.latest_state()->utime : 0, "bridge_end",
                                 r.end + "; " + describe_timing(r.timing) + "; supervisor " + to_string(r.mode) +
                                     (r.fault.empty() ? "" : " after " + r.fault),
                                 r.timing.jitter_p99_us);
  bus_lcm.publish(channel::kEvent, &e);
  return r;
}

// How the run ended, on stderr, and with --json its summary on stdout (zimp live reads it).
void report(const RunSummary& r, const std::string& sim_lcm_url, bool json) {
  std::cerr << "zimp-bridge: " << r.end << "; " << describe_timing(r.timing) << "; supervisor " << to_string(r.mode)
            << (r.fault.empty() ? "" : " after " + r.fault) << "\n";
  if (!json) return;
  nlohmann::json j = {{"end", r.end},
                      {"stop", r.stop},
                      {"ticks", r.timing.ticks},
                      {"overruns", r.timing.overruns},
                      {"jitter_p50_us", r.timing.jitter_p50_us},
                      {"jitter_p99_us", r.timing.jitter_p99_us},
                      {"jitter_max_us", r.timing.jitter_max_us},
                      {"supervisor_mode", to_string(r.mode)},
                      {"fault", r.fault},
                      {"states_published", r.states_published},
                      {"commands_passed", r.commands_passed},
                      {"values_clamped", r.values_clamped},
                      {"max_command_age_active_s", r.max_command_age_active_s}};
  if (!sim_lcm_url.empty()) j["sim_lcm_url"] = sim_lcm_url;
  print_json(j);
}

StopRule stop_rule(bool lie_down_on_stop, double stop_after_s) {
  StopRule rule{lie_down_on_stop, std::nullopt};
  if (stop_after_s > 0) rule.stop_after_us = static_cast<int64_t>(std::llround(stop_after_s * 1e6));
  return rule;
}

int replay_ticks(const BridgeParams& params, const std::string& log, bool json) {
  const BridgeReplayResult r = replay_bridge(params, log);
  if (json) {
    nlohmann::json j = replay::comparison_json(r.comparison);
    j["ticks"] = r.ticks;
    print_json(j);
  } else {
    std::cout << log << " through zimp-bridge: "
              << replay::describe_comparison(r.comparison, " of " + std::to_string(r.ticks) + " ticks");
  }
  return r.identical() ? kExitOk : kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zimp-bridge: between the LCM bus and the robot. At the robot's control rate (500 Hz) it publishes ALIENGO_STATE "
      "(base from the state estimator, base_source BASE_FROM_ESTIMATOR) and ARM_STATE, takes ALIENGO_COMMAND through "
      "the safety supervisor (watchdogs, clamps, e-stop from ZIMP_TELEOP or 'e' on the terminal; damping then lying "
      "down on a fault, the reason on ZIMP_EVENT). --link sim: zimp-sim in realtime on a private LCM URL is the "
      "robot; --link unitree: the Aliengo through the Unitree legacy SDK (a build with -DZIMP_UNITREE_SDK_DIR). See "
      "deploy/README.md."};
  std::string config_path, url = default_lcm_url(), link_name = "sim", scenario, sim_url, sim_log, unitree_config, replay_log;
  double duration = -1.0, stop_after = -1.0;
  bool json = false, no_realtime = false, describe_links = false, lie_down_on_stop = false;
  app.add_option("--config", config_path, "bridge YAML (datasets/configs/bridge.yaml); required unless --describe-links");
  app.add_option("--lcm-url", url, "LCM provider URL of the bus")->capture_default_str();
  app.add_option("--link", link_name, "the robot: sim (zimp-sim, realtime) or unitree (only in a build with the SDK)")
      ->capture_default_str();
  app.add_option("--scenario", scenario, "--link sim: the scenario zimp-sim runs");
  app.add_option("--sim-lcm-url", sim_url, "--link sim: zimp-sim's private LCM URL (default: a reserved port)");
  app.add_option("--sim-log", sim_log, "--link sim: zimp-sim's stdout and stderr to this file");
  app.add_option("--duration", duration, "--link sim: seconds of sim time, instead of the scenario's");
  app.add_option("--stop-after", stop_after,
                 "wall seconds after which the bridge stops as on a signal (with a lie-down stop: brings the robot down "
                 "first); default: until a signal or the link's end")
      ->check(CLI::PositiveNumber);
  app.add_option("--unitree-config", unitree_config, "--link unitree: the link's YAML (datasets/configs/unitree_link.yaml)");
  app.add_option("--replay", replay_log,
                 "replay a live log's bridge ticks (ZIMP_BRIDGE_TICK) through this build's estimator and supervisor with "
                 "--config, and compare what they publish and send with the log (exit 0 identical, 1 not)");
  app.add_flag("--json", json, "print the run's summary (or the replay's comparison) as one JSON document on stdout");
  app.add_flag("--no-realtime", no_realtime, "do not ask for SCHED_FIFO and mlockall");
  app.add_flag("--lie-down-on-stop", lie_down_on_stop,
               "--link sim: on a signal or at --stop-after, e-stop and end once the supervisor has the robot down, as "
               "--link unitree always does (a second signal ends at once, exit 1)");
  app.add_flag("--describe-links", describe_links,
               "print the robot links this build has as JSON ({\"links\": [...], \"unitree_sdk\": bool}) and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-bridge: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (describe_links) {
#ifdef ZIMP_HAVE_UNITREE_SDK
    print_json({{"links", {"sim", "unitree"}}, {"unitree_sdk", true}});
#else
    print_json({{"links", {"sim"}}, {"unitree_sdk", false}});
#endif
    return kExitOk;
  }
  if (config_path.empty()) {
    std::cerr << "zimp-bridge: --config is required\n";
    return kExitBadInput;
  }
  return run_reporting_errors("zimp-bridge", [&] {
    const BridgeParams params = load_bridge_config(config_path);
    if (!replay_log.empty()) return replay_ticks(params, replay_log, json);
    if (link_name == "unitree") {
      if (unitree_config.empty()) throw InputError("--link unitree: --unitree-config FILE is required");
      const UnitreeLinkParams up = load_unitree_link_config(unitree_config);
#ifdef ZIMP_HAVE_UNITREE_SDK
      lcm::LCM bus_lcm(url);
      if (!bus_lcm.good()) throw InputError("--lcm-url '" + url + "': cannot open LCM");
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      Bus bus(bus_lcm);
      if (!no_realtime) try_realtime(false);
      UnitreeLink link(up);
      const RunSummary r = run(params, link, bus_lcm, bus, isatty(STDIN_FILENO) != 0, stop_rule(true, stop_after));
      report(r, "", json);
      return r.mode == SupervisorMode::Down ? kExitOk : kExitFailed;
#else
      (void)up;
      throw InputError("--link unitree: this build has no Unitree SDK (configure with -DZIMP_UNITREE_SDK_DIR=...; deploy/README.md)");
#endif
    }
    if (link_name != "sim") throw InputError("--link '" + link_name + "': expected sim or unitree");
    if (scenario.empty()) throw InputError("--link sim: --scenario FILE is required");
    const std::string sim = replay::sim_binary();
    replay::describe_scenario(sim, scenario);  // zimp-sim's one line for a bad scenario
    lcm::LCM bus_lcm(url);
    if (!bus_lcm.good()) throw InputError("--lcm-url '" + url + "': cannot open LCM");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Bus bus(bus_lcm);
    SimLinkOptions so;
    so.scenario = scenario;
    so.sim_binary = sim;
    so.private_url = sim_url;
    so.duration_s = duration;
    so.sim_log = sim_log;
    // Before zimp-sim starts, so that it inherits SCHED_FIFO: it stands in for the robot's low
    // level, a microcontroller that never waits for this machine's other work (a zimp-sim at
    // normal priority was late by 22 ms under load, a stale state to the supervisor).
    if (!no_realtime) try_realtime(false);
    SimLink link(so, bus_lcm);
    const RunSummary r = run(params, link, bus_lcm, bus, isatty(STDIN_FILENO) != 0, stop_rule(lie_down_on_stop, stop_after));
    link.stop();
    report(r, link.private_url(), json);
    if (r.stop.empty()) return link.ended_cleanly() ? kExitOk : kExitFailed;
    return !lie_down_on_stop || r.mode == SupervisorMode::Down ? kExitOk : kExitFailed;
  });
}
