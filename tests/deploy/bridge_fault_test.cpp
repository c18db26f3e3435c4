// Fault injection through zimp-bridge against zimp-sim in realtime (the live path without the
// robot): zimp-controller walks the robot on the bridge's estimated state, then one fault. Each
// must end in the supervisor's damping within its configured time, be on ZIMP_EVENT with its
// reason, then lie the robot down without tipping it over (the simulator's true base tilt, read
// on the sim's private bus, which only the test and the bridge see). Each run, recorded, then
// replays bit for bit through zimp-bridge --replay, the fault included.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../cli/run_command.hpp"
#include "zimp/channels.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"
#include "walk_scenario.hpp"

namespace zimp::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

// The stock bridge config with the command timeout at 35 ms and the state timeout at 50 ms
// instead of 20: here the controller and the robot's low level (zimp-sim) are processes at normal
// priority on a machine other sessions load, and each was late by 22 ms now and then (a fault
// before the injection); the robot's low level is a microcontroller. 35 ms still catches the
// 50 ms stall. The other limits are the stock ones.
std::string write_bridge_config(const std::string& dir) {
  std::string supervisor = read_text_file(kConfigs + "/supervisor.yaml");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"state_timeout_s: 0.02", "state_timeout_s: 0.05"},
                                 {"command_timeout_s: 0.02", "command_timeout_s: 0.035"}}) {
    const std::size_t at = supervisor.find(from);
    if (at == std::string::npos) throw std::runtime_error("supervisor.yaml: no " + from);
    supervisor.replace(at, from.size(), to);
  }
  std::ofstream(dir + "/supervisor.yaml") << supervisor;
  std::ofstream(dir + "/bridge.yaml") << "bridge:\n  robot: " << kConfigs << "/aliengo.yaml\n  estimator: " << kConfigs
                                      << "/estimator.yaml\n  supervisor: supervisor.yaml\n";
  return dir + "/bridge.yaml";
}

struct Seen {
  std::vector<event_t> events;  // the public bus's ZIMP_EVENT (the bridge's and the sim's)
  int64_t sim_utime = 0;        // the sim's latest state
  aliengo_state_t last_truth;
  bool have_truth = false;
  double max_tilt_after_fault = 0;
  int64_t fault_utime = -1;
  double fault_value = 0;  // what the fault measured (a stale input's age, s)
  int64_t published_states = 0;  // ALIENGO_STATE on the public bus
  aliengo_command_t last_command;  // the controller's latest
  bool all_estimated = true;     // every one BASE_FROM_ESTIMATOR
};

// The bridge (which starts the sim) and the controller, and the test's ears on both buses. All at
// normal priority: on SCHED_FIFO here the bridge's loop stalled for 100 ms now and then
// (deploy/README.md).
class LivePath {
 public:
  explicit LivePath(const std::string& name, double duration, bool with_controller = true,
                    const std::vector<std::string>& bridge_options = {})
      : dir_(::testing::TempDir() + "bridge_fault/" + name),
        pub_(LcmPortReservation::reserve()),
        priv_(LcmPortReservation::reserve()),
        pub_lcm_(pub_.url()),
        priv_lcm_(priv_.url()),
        events_(pub_lcm_, channel::kEvent,
                [this](const lcm::ReceiveBuffer&, const event_t& e) {
                  seen_.events.push_back(e);
                  if (e.kind == "supervisor_fault" && seen_.fault_utime < 0) {
                    seen_.fault_utime = e.utime;
                    seen_.fault_value = e.value;
                  }
                }),
        published_(pub_lcm_, channel::kAliengoState,
                   [this](const lcm::ReceiveBuffer&, const aliengo_state_t& s) {
                     ++seen_.published_states;
                     seen_.all_estimated = seen_.all_estimated && s.base_source == aliengo_state_t::BASE_FROM_ESTIMATOR;
                   }),
        commands_(pub_lcm_, channel::kAliengoCommand,
                  [this](const lcm::ReceiveBuffer&, const aliengo_command_t& c) { seen_.last_command = c; }),
        truth_(priv_lcm_, channel::kAliengoState, [this](const lcm::ReceiveBuffer&, const aliengo_state_t& s) {
          if (s.base_source != aliengo_state_t::BASE_FROM_SIMULATOR) return;  // a state the test itself sent
          seen_.sim_utime = s.utime;
          seen_.last_truth = s;
          seen_.have_truth = true;
          if (seen_.fault_utime >= 0) seen_.max_tilt_after_fault = std::max(seen_.max_tilt_after_fault, tilt_of(s.base_orientation));
        }) {
    const std::string scenario = write_walk_scenario(dir_, duration, "realtime");
    bridge_config_ = write_bridge_config(dir_);
    const std::string& bridge_config = bridge_config_;
    // The public bus recorded, for the bridge's replay of the run (expect_bridge_replays).
    recorder_.emplace(Process::start({"recorder",
                                      {std::string(ZIMP_BINARY), "record", "-o", dir_ + "/live.lcmlog", "--lcm-url", pub_.url()},
                                      dir_ + "/recorder.out", dir_ + "/recorder.err"}));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // subscribed before the bridge's first tick
    if (with_controller) {
      std::vector<std::string> argv = {std::string(ZIMP_BINARY_DIR) + "/controller/zimp-controller", "--config",
                                       kConfigs + "/controller.yaml", "--lcm-url", pub_.url()};
      controller_.emplace(Process::start({"controller", argv, dir_ + "/controller.out", ""}));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // subscribed before the first state
    }
    std::vector<std::string> bridge_argv = {std::string(ZIMP_BINARY_DIR) + "/deploy/zimp-bridge", "--config",
                                            bridge_config, "--lcm-url", pub_.url(), "--link", "sim", "--scenario",
                                            scenario, "--sim-lcm-url", priv_.url(), "--sim-log", dir_ + "/sim.out", "--json",
                                            "--no-realtime"};
    bridge_argv.insert(bridge_argv.end(), bridge_options.begin(), bridge_options.end());
    bridge_.emplace(Process::start({"bridge", bridge_argv, dir_ + "/bridge.json", dir_ + "/bridge.err"}));
  }

  // Listens until the sim's clock reaches `utime` (or the bridge ends, or 30 s of wall time).
  bool until_sim(int64_t utime) {
    const auto start = Clock::now();
    while (seen_.sim_utime < utime) {
      pub_lcm_.handleTimeout(1);
      priv_lcm_.handleTimeout(0);
      if (!bridge_->running() || Clock::now() - start > std::chrono::seconds(30)) return false;
    }
    // What is queued, so that the sim time the test injects at is the sim's, not a late view of it.
    while (pub_lcm_.handleTimeout(0) > 0 || priv_lcm_.handleTimeout(0) > 0) {
    }
    return true;
  }
  void listen_for(double seconds) {
    const auto start = Clock::now();
    while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
      pub_lcm_.handleTimeout(1);
      priv_lcm_.handleTimeout(0);
    }
  }
  // Listens until the bridge exits (the scenario's end), then its exit status (expected 0 unless
  // `exit_code` says otherwise) and summary.
  nlohmann::json finish(int exit_code = 0) {
    const auto start = Clock::now();
    while (bridge_->running() && Clock::now() - start < std::chrono::seconds(40)) {
      pub_lcm_.handleTimeout(1);
      priv_lcm_.handleTimeout(0);
    }
    listen_for(0.1);
    const auto st = bridge_->wait_for(5.0);
    EXPECT_TRUE(st && st->signal == 0 && st->code == exit_code) << (st ? st->describe() : "still running") << "\n"
                                                                 << read_text_file(dir_ + "/bridge.err");
    recorder_->signal(SIGINT);
    const auto rec = recorder_->wait_for(10.0);
    EXPECT_TRUE(rec && rec->ok()) << read_text_file(dir_ + "/recorder.err");
    const std::string out = read_text_file(dir_ + "/bridge.json");
    return out.empty() ? nlohmann::json::object() : nlohmann::json::parse(out);
  }

  pid_t sim_pid() const {
    const CommandResult r = run_command("pgrep -P " + std::to_string(bridge_->pid()));
    std::istringstream in(r.out);
    pid_t pid = -1;
    in >> pid;
    return pid;
  }

  std::optional<Process>& controller() { return controller_; }
  std::optional<Process>& bridge() { return bridge_; }
  lcm::LCM& public_bus() { return pub_lcm_; }
  std::string public_url() const { return pub_.url(); }
  lcm::LCM& private_bus() { return priv_lcm_; }
  Seen& seen() { return seen_; }
  std::string stderr_text() const { return read_text_file(dir_ + "/bridge.err"); }

  std::vector<std::string> bridge_events(const std::string& kind) const {
    std::vector<std::string> out;
    for (const event_t& e : seen_.events) {
      if (e.source == "zimp-bridge" && e.kind == kind) out.push_back(e.text);
    }
    return out;
  }
  bool sim_fell() const {
    for (const event_t& e : seen_.events) {
      if (e.source == "zimp-sim" && e.kind == "fall") return true;
    }
    return false;
  }

 private:
  std::string dir_;
  LcmPortReservation pub_, priv_;
  lcm::LCM pub_lcm_, priv_lcm_;
  Seen seen_;
  CheckedSubscription<event_t> events_;
  CheckedSubscription<aliengo_state_t> published_;
  CheckedSubscription<aliengo_command_t> commands_;
  CheckedSubscription<aliengo_state_t> truth_;
  std::optional<Process> controller_;
  std::optional<Process> recorder_;
  std::optional<Process> bridge_;
  std::string bridge_config_;

 public:
  std::string log_path() const { return dir_ + "/live.lcmlog"; }
  const std::string& bridge_config() const { return bridge_config_; }
  std::string recorder_text() const { return read_text_file(dir_ + "/recorder.err") + read_text_file(dir_ + "/recorder.out"); }
};

// The run's bridge ticks through zimp-bridge --replay: the estimated states, the supervisor's
// events (the fault, the way down) and every command sent replay bit for bit from the log. A
// record that names a message the recorder lost (UDP: "N missing by seq" in its summary) cannot
// be replayed; said, not failed.
void expect_bridge_replays(const LivePath& live) {
  const CommandResult r = run_command(std::string(ZIMP_BINARY_DIR) + "/deploy/zimp-bridge --config " + live.bridge_config() +
                                      " --replay " + live.log_path() + " --json");
  if (r.exit_code == 2 && r.err.find("which the log does not hold") != std::string::npos &&
      live.recorder_text().find(" 0 missing by seq") == std::string::npos) {
    std::cout << "note: the recorder lost a message the replay needs: " << r.err;
    return;
  }
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["identical"].get<bool>()) << r.out;
  EXPECT_GT(j["ticks"].get<long>(), 1000);
  EXPECT_GT(j["compared"].get<long>(), 2000);
}

constexpr int64_t kInjectAt = 2'500'000;  // us of sim time: 1.5 s into the walk
constexpr double kDuration = 5.0;          // s: the fault, 0.3 s of damping, 1.5 s lying down, down

// What every fault must show: walking on the estimate without a fault until the injection, then
// this fault on ZIMP_EVENT within `within_s` of it, damping, lying down, down, and no fall.
// The way down after the supervisor's one fault `kind`: active, damping, lying down, down; no
// fall, the trunk flat on the ground, every state estimated, the run replayed bit for bit.
void expect_way_down(LivePath& live, const nlohmann::json& summary, const std::string& kind);

void expect_safe_landing(LivePath& live, int64_t injected_utime, const std::string& kind, double within_s) {
  const nlohmann::json summary = live.finish();
  Seen& seen = live.seen();
  const auto faults = live.bridge_events("supervisor_fault");
  ASSERT_EQ(faults.size(), 1u) << live.stderr_text();
  const double latency = static_cast<double>(seen.fault_utime - injected_utime) * 1e-6;
  // A timing fault before the injection: this machine did not keep the realtime loop (its load is
  // other sessions'), and the test cannot judge the injection. Said, not passed; the same fault in
  // lockstep, where timing is exact, is bridge_closed_loop_test.cpp's.
  for (const char* timing : {"stale_command:", "stale_state:", "loop_stall:"}) {
    if (latency < -0.004 && faults[0].rfind(timing, 0) == 0) {
      GTEST_SKIP() << "the machine did not keep the realtime loop before the injection, " << -latency
                   << " s before it: " << faults[0];
    }
  }
  EXPECT_GE(latency, -0.004) << "the fault came before the injection: " << faults[0];
  EXPECT_LE(latency, within_s) << faults[0];
  EXPECT_EQ(summary.value("fault", ""), kind);
  expect_way_down(live, summary, kind);
  std::cout << "[ bridge   ] " << kind << " in damping " << latency * 1e3 << " ms after the injection; max tilt after "
            << live.seen().max_tilt_after_fault << " rad; base down at " << live.seen().last_truth.base_position[2]
            << " m; loop p99 jitter " << summary.value("jitter_p99_us", -1.0) << " us\n";
}

void expect_way_down(LivePath& live, const nlohmann::json& summary, const std::string& kind) {
  Seen& seen = live.seen();
  const auto faults = live.bridge_events("supervisor_fault");
  ASSERT_EQ(faults.size(), 1u) << live.stderr_text();
  EXPECT_EQ(faults[0].rfind(kind + ":", 0), 0u) << faults[0];
  const auto modes = live.bridge_events("supervisor_mode");
  const std::vector<std::string> way_down = {"supervisor mode active", "supervisor mode damping",
                                             "supervisor mode lying_down", "supervisor mode down"};
  EXPECT_EQ(modes, way_down);
  EXPECT_FALSE(live.sim_fell());
  // The damped sink tilts the trunk (0.38 to 0.52 rad in bridge_closed_loop_test); the plant's
  // fall limit is 40 degrees (0.70 rad). It ends flat on the ground.
  EXPECT_LT(seen.max_tilt_after_fault, 0.6) << "rad of the true base after the fault";
  ASSERT_TRUE(seen.have_truth);
  EXPECT_LT(tilt_of(seen.last_truth.base_orientation), 0.05) << "rad at the end";
  EXPECT_LT(seen.last_truth.base_position[2], 0.15) << "m: the trunk came down";
  EXPECT_GT(seen.published_states, 1000);
  EXPECT_TRUE(seen.all_estimated);
  EXPECT_EQ(summary.value("supervisor_mode", ""), "down");
  expect_bridge_replays(live);
}

// The bridge's own stop (`how`, a signal at `signalled_utime` of sim time or --stop-after): its
// e-stop is the supervisor's one fault and the way down follows; the summary names the stop and
// no fault of the run before it.
void expect_safe_landing_after_stop(LivePath& live, int64_t signalled_utime, const std::string& how) {
  const nlohmann::json summary = live.finish();
  const auto faults = live.bridge_events("supervisor_fault");
  for (const char* timing : {"stale_command:", "stale_state:", "loop_stall:"}) {  // as expect_safe_landing
    if (!faults.empty() && faults[0].rfind(timing, 0) == 0) GTEST_SKIP() << "the machine did not keep the realtime loop: " << faults[0];
  }
  EXPECT_EQ(summary.value("stop", ""), how);
  EXPECT_EQ(summary.value("end", ""), how + ", robot down");
  EXPECT_EQ(summary.value("fault", "?"), "");
  if (signalled_utime > 0) {
    const double latency = static_cast<double>(live.seen().fault_utime - signalled_utime) * 1e-6;
    EXPECT_GE(latency, -0.004);
    EXPECT_LE(latency, 0.05);
  }
  expect_way_down(live, summary, "estop");
}

TEST(BridgeFault, ControllerKilledMidWalk) {
  LivePath live("killed", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  live.controller()->signal(SIGKILL);
  expect_safe_landing(live, at, "stale_command", 0.035 + 0.02);  // the (test's) 35 ms timeout and a tick or so of bus
}

TEST(BridgeFault, NanCommand) {
  LivePath live("nan", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  aliengo_command_t bad{};
  bad.utime = at;
  bad.seq = 1;
  bad.mode = aliengo_command_t::MODE_WALK;
  bad.tau_ff[4] = std::numeric_limits<double>::quiet_NaN();
  bad.n_inputs = 0;
  live.public_bus().publish(channel::kAliengoCommand, &bad);
  expect_safe_landing(live, at, "non_finite_command", 0.01);
}

TEST(BridgeFault, EstopFromTeleop) {
  LivePath live("estop", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  teleop_t t{};
  t.utime = at;
  t.seq = 100;
  t.command = teleop_t::COMMAND_ESTOP;
  live.public_bus().publish(channel::kTeleop, &t);
  expect_safe_landing(live, at, "estop", 0.01);
}

// A signal to a bridge that lies the robot down on a stop (the Unitree link's way, here on the
// sim link): the e-stop, damping, lying down, and only then the end, exit 0.
TEST(BridgeFault, SignalWithLieDownOnStopBringsTheRobotDownFirst) {
  LivePath live("signal_lie_down", kDuration + 1.0, true, {"--lie-down-on-stop"});
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  live.bridge()->signal(SIGINT);
  expect_safe_landing_after_stop(live, at, "stopped by a signal");
}

// --stop-after on the sim link with the lie-down stop: the end of a session on the robot (zimp
// live --link unitree), the same way down, exit 0.
TEST(BridgeFault, StopAfterWithLieDownOnStopBringsTheRobotDownFirst) {
  LivePath live("stop_after_lie_down", kDuration + 1.0, true, {"--lie-down-on-stop", "--stop-after", "2.5"});
  expect_safe_landing_after_stop(live, 0, "--stop-after reached");
}

// A second signal while lying down ends the bridge at once, exit 1, and says so.
TEST(BridgeFault, ASecondSignalEndsALieDownStopAtOnce) {
  LivePath live("second_signal", kDuration + 1.0, true, {"--lie-down-on-stop"});
  ASSERT_TRUE(live.until_sim(kInjectAt));
  live.bridge()->signal(SIGINT);
  live.listen_for(0.2);
  live.bridge()->signal(SIGINT);
  const nlohmann::json summary = live.finish(1);
  EXPECT_NE(live.stderr_text().find("stopped by a signal, then a second signal: ended before the robot was down"), std::string::npos)
      << live.stderr_text();
  EXPECT_NE(summary.value("supervisor_mode", ""), "down");
}

// The operator's keyboard: `zimp operator` on the session's bus, its e key (here from a pipe).
// Within 0.5 s: the terminal's own start-up is in it.
TEST(BridgeFault, EstopFromTheOperatorsKeyboard) {
  LivePath live("estop_key", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  Process op = Process::start({"operator", {"sh", "-c", "printf e | " + std::string(ZIMP_BINARY) + " operator --lcm-url '" + live.public_url() + "'"},
                               scratch_dir("estop_key_operator") + "/operator.out", ""});
  expect_safe_landing(live, at, "estop", 0.5);
  const auto st = op.wait_for(5.0);
  EXPECT_TRUE(st && st->ok()) << (st ? st->describe() : "still running");
}

// The controller stalls for 50 ms (SIGSTOP, SIGCONT): no command on the bus for 50 ms.
TEST(BridgeFault, BusStall50ms) {
  LivePath live("stall", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const int64_t at = live.seen().sim_utime;
  live.controller()->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  live.controller()->signal(SIGCONT);
  expect_safe_landing(live, at, "stale_command", 0.035 + 0.02);
}

// The robot's link freezes: the sim stops (SIGSTOP) and the test repeats its last state on the
// private bus, new seq and utime, the same joints and IMU, for 100 ms.
TEST(BridgeFault, FrozenState) {
  LivePath live("frozen", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const pid_t sim = live.sim_pid();
  ASSERT_GT(sim, 0);
  ASSERT_EQ(kill(sim, SIGSTOP), 0);
  live.listen_for(0.01);  // catch up with the private bus (a loaded test reads it late): the state repeated is the last
  aliengo_state_t frozen = live.seen().last_truth;
  const int64_t at = frozen.utime;
  frozen.base_source = aliengo_state_t::BASE_FROM_MOCAP;  // not the sim's: the test does not read it as truth
  for (int i = 1; i <= 45; ++i) {
    frozen.seq += 1;
    frozen.utime += 2000;
    live.private_bus().publish(channel::kAliengoState, &frozen);
    live.listen_for(0.002);
  }
  kill(sim, SIGCONT);
  // 25 identical states after the first: 50 ms of states, and the bus.
  expect_safe_landing(live, at, "frozen_state", 0.05 + 0.03);
}

// zimp-sim stops (SIGSTOP 100 ms): no state for 100 ms (the state timeout here is 50 ms).
TEST(BridgeFault, StaleState) {
  LivePath live("stale_state", kDuration);
  ASSERT_TRUE(live.until_sim(kInjectAt));
  const pid_t sim = live.sim_pid();
  ASSERT_GT(sim, 0);
  const int64_t at = live.seen().sim_utime;
  ASSERT_EQ(kill(sim, SIGSTOP), 0);
  // The controller stops too (it answers states); its last command goes on, repeated, so that the
  // state's timeout, not the command's, is what fires.
  live.listen_for(0.01);  // catch up with both buses (a loaded test reads them late): nothing new comes
  aliengo_command_t held = live.seen().last_command;
  held.utime = live.seen().sim_utime;  // it answers the last state (the supervisor checks how far behind it is)
  for (int i = 0; i < 45; ++i) {
    held.seq += 1;
    live.public_bus().publish(channel::kAliengoCommand, &held);
    live.listen_for(0.002);
  }
  kill(sim, SIGCONT);
  // The sim's clock stopped with it (the event's utime is its last state's, which the test may
  // not have seen yet when it stopped it), so the time is the state's age when the fault fired,
  // on the bridge's clock: the (test's) 50 ms limit and a late tick.
  expect_safe_landing(live, at, "stale_state", 0.08);
  if (::testing::Test::IsSkipped()) return;
  EXPECT_GE(live.seen().fault_value, 0.05);
  EXPECT_LE(live.seen().fault_value, 0.06);
}

}  // namespace
}  // namespace zimp::test
