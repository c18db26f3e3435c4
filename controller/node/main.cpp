// zimp-controller: the LCM shell around the controller node (controller/node.hpp: the latest
// message of each input channel, one step() per ALIENGO_STATE, the solve timed), publishing what
// it returns (controller/README.md).

#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

#include "zimp/channels.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/node_ready.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/node.hpp"
#include "replay_mode.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// The LCM side of the node: every channel through CheckedSubscription (a damaged packet is
// refused with an event, never decoded by LCM's resize-first code, which would end the process),
// each message handed to the node, its outputs published in order.
class LcmShell {
 public:
  LcmShell(lcm::LCM& lcm, zimp::controller::ControllerParams params, zimp::controller::SolveClock clock, bool wait_for_wrench)
      : lcm_(lcm),
        // Lockstep (thread-cpu): nothing runs beside a solve, so it is solved in the tick that
        // asks; live, on the node's own thread (node.hpp SolveExecution). The same bits.
        node_(std::move(params), clock,
              clock == zimp::controller::SolveClock::Wall ? zimp::controller::SolveExecution::Thread
                                                          : zimp::controller::SolveExecution::Inline),
        wait_for_wrench_(wait_for_wrench) {}

  void subscribe() {
    namespace ch = zimp::channel;
    state_sub_ = subscribe<zimp::aliengo_state_t>(ch::kAliengoState, [this](const zimp::aliengo_state_t& m) { on_state(m); });
    arm_sub_ = subscribe<zimp::arm_state_t>(ch::kArmState, [this](const zimp::arm_state_t& m) { node_.on_arm(m); });
    wrench_sub_ = subscribe<zimp::wrench_t>(ch::kWrench, [this](const zimp::wrench_t& m) { on_wrench(m); });
    teleop_sub_ = subscribe<zimp::teleop_t>(ch::kTeleop, [this](const zimp::teleop_t& m) { node_.on_teleop(m); });
    terrain_sub_ = subscribe<zimp::terrain_t>(ch::kTerrain, [this](const zimp::terrain_t& m) { node_.on_terrain(m); });
  }

  // A state waiting for its wrench that has not come in this long is answered without it (an
  // observer that refused the tick): the session goes on, timing decides that one tick.
  void answer_overdue() {
    if (pending_ && std::chrono::steady_clock::now() - pending_since_ > std::chrono::seconds(1)) step(take_pending());
  }

 private:
  template <typename T, typename F>
  std::unique_ptr<zimp::CheckedSubscription<T>> subscribe(const char* channel, F on_message) {
    return std::make_unique<zimp::CheckedSubscription<T>>(
        lcm_, channel, [on_message](const lcm::ReceiveBuffer&, const T& m) { on_message(m); },
        [this](const std::string& ch, std::size_t size) {
          const zimp::event_t e = node_.refused(ch, size);
          lcm_.publish(zimp::channel::kEvent, &e);
        });
  }

  static bool names(const zimp::wrench_t& w, const zimp::aliengo_state_t& s) {
    for (const zimp::input_ref_t& r : w.inputs) {
      if (r.channel == zimp::channel::kAliengoState) return r.seq == s.seq && r.utime == s.utime;
    }
    return false;
  }

  zimp::aliengo_state_t take_pending() {
    const zimp::aliengo_state_t s = *pending_;
    pending_.reset();
    return s;
  }

  // With --wait-for-wrench the tick waits for the ZIMP_WRENCH the observer computes from the same
  // state (whichever of the two arrives first), so the step sees that tick's wrench in any timing.
  void on_state(const zimp::aliengo_state_t& msg) {
    if (!wait_for_wrench_ || (last_wrench_ && names(*last_wrench_, msg))) {
      step(msg);
      return;
    }
    if (pending_) step(take_pending());  // a newer state: the older one is not held any longer
    pending_ = msg;
    pending_since_ = std::chrono::steady_clock::now();
  }

  void on_wrench(const zimp::wrench_t& m) {
    node_.on_wrench(m);
    last_wrench_ = m;
    if (pending_ && names(m, *pending_)) step(take_pending());
  }

  void step(const zimp::aliengo_state_t& msg) {
    const zimp::controller::NodeOutputs out = node_.on_state(msg);
    for (const auto& e : out.events) lcm_.publish(zimp::channel::kEvent, &e);
    if (out.gait) lcm_.publish(zimp::channel::kGait, &*out.gait);
    if (out.plan) lcm_.publish(zimp::channel::kPlan, &*out.plan);
    lcm_.publish(zimp::channel::kAliengoCommand, &out.command);  // last: in lockstep it releases the sim
  }

  lcm::LCM& lcm_;
  zimp::controller::ControllerNode node_;
  const bool wait_for_wrench_;
  std::optional<zimp::wrench_t> last_wrench_;
  std::optional<zimp::aliengo_state_t> pending_;
  std::chrono::steady_clock::time_point pending_since_{};
  std::unique_ptr<zimp::CheckedSubscription<zimp::aliengo_state_t>> state_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::arm_state_t>> arm_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::wrench_t>> wrench_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::teleop_t>> teleop_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::terrain_t>> terrain_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zimp-controller: crawl gaits and the nominal SRBD MPC with the ZMP constraint. Answers every ALIENGO_STATE "
      "with one ALIENGO_COMMAND; publishes ZIMP_PLAN at each MPC update, ZIMP_GAIT on contact changes and "
      "ZIMP_EVENT on safe-mode entry. See controller/README.md."};
  std::string config_path, robot_path, gait_path, url = zimp::default_lcm_url();
  std::string feed_path, out_path;
  bool describe = false, wait_for_wrench = false;
  std::string solve_clock = "wall", regime;
  double payload_kg = -1.0;
  app.add_option("--config", config_path, "controller YAML (datasets/configs/controller.yaml); required unless --describe-io");
  app.add_option("--robot", robot_path, "robot YAML, instead of the one the config names");
  app.add_option("--gait", gait_path, "gait YAML, instead of the one the config names");
  app.add_option("--lcm-url", url, "LCM provider URL")->capture_default_str();
  app.add_option("--payload", payload_kg, "kg on the arm, instead of the config's static_arm.payload")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--regime", regime, "ud, cd or od: the ARMPC's springs, instead of the config's armpc.regime");
  app.add_option("--solve-clock", solve_clock,
                 "what times a tick against safety.solve_deadline_s: wall (live, realtime) or thread-cpu (lockstep "
                 "sessions on a shared machine)")
      ->check(CLI::IsMember({"wall", "thread-cpu"}))
      ->capture_default_str();
  app.add_flag("--wait-for-wrench", wait_for_wrench,
               "lockstep with zimp-observer: answer each ALIENGO_STATE once the ZIMP_WRENCH computed from it has arrived "
               "(zimp session passes it), so every tick sees its own tick's wrench");
  app.add_flag("--describe-io", describe, "print the input and output channels as JSON (what zimp replay reads) and exit");
  auto* feed_opt = app.add_option("--replay-feed", feed_path,
                                  "replay mode: step over this feed (a plain LCM log zimp replay builds), no LCM");
  app.add_option("--replay-out", out_path, "replay mode: write the outputs here (plain LCM log)")->needs(feed_opt);
  feed_opt->needs("--replay-out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-controller: " << e.what() << "\n";
    return zimp::kExitBadInput;
  }
  if (describe) {
    std::cout << zimp::controller::describe_io() << "\n";
    return zimp::kExitOk;
  }
  if (config_path.empty()) {
    std::cerr << "zimp-controller: --config is required\n";
    return zimp::kExitBadInput;
  }
  return zimp::run_reporting_errors("zimp-controller", [&] {
    zimp::controller::ControllerParams params = zimp::controller::load_controller_params(config_path, robot_path, gait_path, payload_kg, regime);
    if (!feed_path.empty()) {
      zimp::controller::replay_feed(std::move(params), feed_path, out_path);
      return zimp::kExitOk;
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) throw zimp::InputError("--lcm-url '" + url + "': cannot open LCM");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    LcmShell shell(lcm, std::move(params),
                   solve_clock == "wall" ? zimp::controller::SolveClock::Wall : zimp::controller::SolveClock::ThreadCpu,
                   wait_for_wrench);
    shell.subscribe();
    zimp::announce_ready();  // subscribed: a harness may start the sim now
    while (g_stop == 0) {
      lcm.handleTimeout(100);
      shell.answer_overdue();
    }
    return zimp::kExitOk;
  });
}
