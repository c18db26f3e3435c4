// zimp-sim: the LCM shell around the sim node's step machine (sim_node.hpp). Lockstep: publish a
// tick's messages, wait for the ALIENGO_COMMAND answering its ALIENGO_STATE, apply it, advance.
// Realtime: advance every tick (the robot's control period) of wall clock with whatever command
// arrived last.
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include "zimp/core/arm_modes.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/sha256.hpp"
#include "zimp/core/config.hpp"
#include "zimp/sim/sim_node.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

using namespace zimp;
using namespace zimp::sim;

class Shell {
 public:
  // Commands come through CheckedSubscription: a damaged packet is refused (counted, and the first
  // one said on ZIMP_EVENT), never decoded by LCM's resize-first code.
  Shell(lcm::LCM& lcm, const SimNode& node)
      : lcm_(lcm),
        node_(node),
        state_(make_node_state(node)),
        commands_(
            lcm, channel::kAliengoCommand, [this](const lcm::ReceiveBuffer&, const aliengo_command_t& c) { on_command(c); },
            [this](const std::string& ch, std::size_t size) { on_refused(ch, size); }) {}

  int run_lockstep(double timeout_s) {
    publish(sim_node_observe(node_, state_));
    while (true) {
      // Every state is answered, the last one too, so the log ends the same way every run.
      if (!wait_for_answer(timeout_s)) {
        finish();
        return g_stop != 0 ? kExitOk : kExitFailed;
      }
      if (sim_node_done(node_, state_)) break;
      sim_node_advance(node_, state_);
      publish(sim_node_observe(node_, state_));
    }
    return finish();
  }

  int run_realtime() {
    using clock = std::chrono::steady_clock;
    const auto tick = std::chrono::microseconds(node_.tick_us);
    auto next = clock::now();
    publish(sim_node_observe(node_, state_));
    while (!sim_node_done(node_, state_) && g_stop == 0) {
      answered_ = false;
      while (lcm_.handleTimeout(0) > 0) {
      }
      // A tick that starts without the answer to the last state runs on an older command: on
      // the robot that is a late controller, so it is counted (and said in sim_end).
      if (!answered_) ++late_ticks_;
      sim_node_advance(node_, state_);
      publish(sim_node_observe(node_, state_));
      next += tick;
      if (clock::now() > next + 10 * tick) next = clock::now();  // far behind: do not try to catch up
      std::this_thread::sleep_until(next);
    }
    return finish();
  }

 private:
  bool wait_for_answer(double timeout_s) {
    answered_ = false;
    const auto waited_from = std::chrono::steady_clock::now();
    while (!answered_) {
      if (g_stop != 0) return false;
      lcm_.handleTimeout(50);
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - waited_from).count();
      if (!answered_ && waited > timeout_s) {
        std::cerr << "zimp-sim: " << channel::kAliengoCommand << ": no command answered " << channel::kAliengoState
                  << " seq " << state_.seq_state - 1 << " within " << timeout_s << " s (lockstep)\n";
        return false;
      }
    }
    return true;
  }

  void on_refused(const std::string& ch, std::size_t size) {
    if (commands_.refused() > 1) return;  // the count is in sim_end
    event_t e;
    e.utime = sim_utime(node_, state_);
    e.seq = state_.seq_event++;
    e.source = kNodeName;
    e.kind = "message_refused";
    e.text = ch + ": " + std::to_string(size) + " bytes that are not one intact message of its type";
    e.value = static_cast<double>(size);
    e.n_inputs = 0;
    lcm_.publish(channel::kEvent, &e);
  }

  void on_command(const aliengo_command_t& command) {
    const aliengo_command_t* cmd = &command;
    // In lockstep only the answer to the last state counts (its utime is the state's); in
    // realtime every command is applied, the last one to arrive wins.
    const bool answers = cmd->utime == sim_utime(node_, state_);
    if (node_.scenario.timing == TimingMode::Lockstep && !answers) return;
    std::vector<event_t> events;
    sim_node_accept_command(node_, state_, *cmd, events);
    for (const event_t& e : events) lcm_.publish(channel::kEvent, &e);
    answered_ = answered_ || answers;
  }

  void publish(const SimOutputs& out) {
    for (const terrain_t& t : out.terrain) lcm_.publish(channel::kTerrain, &t);
    for (const event_t& e : out.events) lcm_.publish(channel::kEvent, &e);
    for (const teleop_t& t : out.teleop) lcm_.publish(channel::kTeleop, &t);
    lcm_.publish(channel::kArmState, &out.arm);
    lcm_.publish(channel::kSimTruth, &out.truth);
    lcm_.publish(channel::kAliengoState, &out.state);  // last: in lockstep it asks for the command
  }

  int finish() {
    const event_t e = sim_end_event(node_, state_, late_ticks_, static_cast<long>(commands_.refused()));
    lcm_.publish(channel::kEvent, &e);
    return kExitOk;
  }

  lcm::LCM& lcm_;
  const SimNode& node_;
  SimNodeState state_;
  CheckedSubscription<aliengo_command_t> commands_;
  bool answered_ = false;
  long late_ticks_ = 0;  // realtime only
};

// The plant of a scenario; a model MuJoCo refuses is the scenario's fault (bad input).
SimNode make_node(const Scenario& scenario, const std::string& config_path) {
  try {
    return SimNode(scenario);
  } catch (const std::runtime_error& e) {
    throw InputError(config_path + ": " + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zimp-sim: the MuJoCo plant of the Aliengo with the passive arm, for one scenario. Publishes ALIENGO_STATE, "
      "ARM_STATE and SIM_TRUTH at 500 Hz (sim time in utime), ZIMP_TERRAIN once, ZIMP_EVENT at disturbance edges, "
      "falls and rejected commands; applies ALIENGO_COMMAND as the Unitree low level does. See sim/README.md."};
  std::string config_path, url = default_lcm_url(), timing, mjcf_path;
  double lockstep_timeout = 10.0;
  double duration = -1.0;
  app.add_option("--config", config_path, "scenario YAML (datasets/configs/scenarios/)")->required();
  app.add_option("--lcm-url", url, "LCM provider URL")->capture_default_str();
  app.add_option("--timing", timing, "lockstep or realtime, instead of the scenario's");
  app.add_option("--duration", duration, "seconds of sim time, instead of the scenario's");
  app.add_option("--lockstep-timeout", lockstep_timeout, "wall seconds to wait for a command in lockstep")
      ->capture_default_str();
  app.add_option("--write-mjcf", mjcf_path, "write the generated MuJoCo model (MJCF) to this file and exit");
  bool describe = false;
  app.add_flag("--describe", describe,
               "check the scenario (and build its plant), print what a session runs as one JSON document and exit: "
               "name, robot, duration_s, timing, the controller, robot, gait, observer and arm configs, payload_kg, regime, every config file, sha256");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-sim: " << e.what() << "\n";
    return kExitBadInput;
  }
  return run_reporting_errors("zimp-sim", [&] {
    Scenario scenario = load_scenario(config_path);
    if (!timing.empty()) {
      if (timing != "lockstep" && timing != "realtime") throw InputError("--timing: expected lockstep or realtime");
      scenario.timing = timing == "lockstep" ? TimingMode::Lockstep : TimingMode::Realtime;
    }
    if (duration > 0) scenario.duration = duration;
    const SimNode node = make_node(scenario, config_path);
    if (describe) {
      print_json({{"name", scenario.name},
                  {"robot", scenario.robot.name},
                  {"duration_s", scenario.duration},
                  {"timing", to_string(scenario.timing)},
                  {"controller_config", scenario.controller_config},
                  {"robot_config", scenario.robot_file.name},
                  {"gait_config", scenario.gait_config},
                  {"observer_config", scenario.observer_config},
                  {"arm_config", scenario.arm_file.name},
                  {"payload_kg", scenario.payload_kg},
                  {"regime", to_string(scenario.regime)},
                  {"config_files", scenario.config_paths()},
                  {"sha256", sha256_hex(scenario.file.text)}});
      return kExitOk;
    }
    if (!mjcf_path.empty()) {
      std::ofstream out(mjcf_path);
      out << node.plant.mjcf();
      if (!out.flush()) throw InputError("--write-mjcf '" + mjcf_path + "': cannot write");
      return kExitOk;
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) throw InputError("--lcm-url '" + url + "': cannot open LCM");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Shell shell(lcm, node);
    return scenario.timing == TimingMode::Lockstep ? shell.run_lockstep(lockstep_timeout) : shell.run_realtime();
  });
}
