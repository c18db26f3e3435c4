// zimp-observer: the LCM shell around the observer node (controller/observer.hpp: the newest
// ARM_STATE kept, one observer_step per ALIENGO_STATE), its ZIMP_WRENCH (and any ZIMP_EVENT)
// published; and its replay mode (replay_mode.hpp). controller/README.md "The observer".

#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

#include "zimp/channels.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/node_ready.hpp"
#include "zimp/controller/messages.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/observer.hpp"
#include "replay_mode.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

namespace ctl = zimp::controller;

class LcmShell {
 public:
  LcmShell(lcm::LCM& lcm, ctl::ObserverParams params) : lcm_(lcm), node_(std::move(params)) {}

  void subscribe() {
    namespace ch = zimp::channel;
    arm_sub_ = subscribe<zimp::arm_state_t>(ch::kArmState, [this](const zimp::arm_state_t& m) { node_.on_arm(m); });
    state_sub_ = subscribe<zimp::aliengo_state_t>(ch::kAliengoState, [this](const zimp::aliengo_state_t& m) { on_state(m); });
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

  void on_state(const zimp::aliengo_state_t& msg) {
    const ctl::ObserverOutputs out = node_.on_state(msg);
    for (const auto& e : out.events) lcm_.publish(zimp::channel::kEvent, &e);
    if (out.wrench) lcm_.publish(zimp::channel::kWrench, &*out.wrench);
  }

  lcm::LCM& lcm_;
  ctl::ObserverNode node_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::arm_state_t>> arm_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::aliengo_state_t>> state_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zimp-observer: the end-effector wrench of the passive arm from its encoders (generalised-momentum observer). "
      "Answers every ALIENGO_STATE with one ZIMP_WRENCH, using the newest ARM_STATE. See controller/README.md."};
  std::string config_path, arm_path, regime, url = zimp::default_lcm_url();
  std::string feed_path, out_path;
  bool describe = false;
  double payload_kg = -1.0;
  app.add_option("--config", config_path, "observer YAML (datasets/configs/observer.yaml); required unless --describe-io");
  app.add_option("--arm", arm_path, "arm YAML, instead of the one the config names");
  app.add_option("--payload", payload_kg, "kg the arm carries, instead of the config's")->check(CLI::NonNegativeNumber);
  app.add_option("--regime", regime, "ud, cd or od, instead of the config's");
  app.add_option("--lcm-url", url, "LCM provider URL")->capture_default_str();
  app.add_flag("--describe-io", describe, "print the input and output channels as JSON (what zimp replay reads) and exit");
  auto* feed_opt = app.add_option("--replay-feed", feed_path,
                                  "replay mode: step over this feed (a plain LCM log zimp replay builds), no LCM");
  app.add_option("--replay-out", out_path, "replay mode: write the outputs here (plain LCM log)")->needs(feed_opt);
  feed_opt->needs("--replay-out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-observer: " << e.what() << "\n";
    return zimp::kExitBadInput;
  }
  if (describe) {
    std::cout << ctl::describe_observer_io() << "\n";
    return zimp::kExitOk;
  }
  if (config_path.empty()) {
    std::cerr << "zimp-observer: --config is required\n";
    return zimp::kExitBadInput;
  }
  return zimp::run_reporting_errors("zimp-observer", [&] {
    ctl::ObserverParams params = ctl::load_observer_params(config_path, arm_path, payload_kg, regime);
    if (!feed_path.empty()) {
      ctl::replay_observer_feed(std::move(params), feed_path, out_path);
      return zimp::kExitOk;
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) throw zimp::InputError("--lcm-url '" + url + "': cannot open LCM");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    LcmShell shell(lcm, std::move(params));
    shell.subscribe();
    zimp::announce_ready();  // subscribed: a harness may start the sim now
    while (g_stop == 0) lcm.handleTimeout(100);
    return zimp::kExitOk;
  });
}
