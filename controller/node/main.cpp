// zimp-controller: the LCM shell around controller::step (controller/README.md). It keeps the
// latest message of each input channel, calls step() once per ALIENGO_STATE, times the MPC solve
// (the only clock read, recorded in ZIMP_PLAN.solve_time_s), and publishes what step returns.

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
#include "zimp/controller/messages.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/solvers.hpp"
#include "zimp/controller/step.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

class ControllerNode {
 public:
  ControllerNode(lcm::LCM& lcm, zimp::controller::ControllerParams params)
      : lcm_(lcm), params_(std::move(params)), solver_(zimp::controller::make_mpc_solver(params_.mpc)) {}

  // Every channel through CheckedSubscription: a damaged packet is refused with an event, never
  // decoded by LCM's resize-first code (which would end the process).
  void subscribe() {
    using zimp::CheckedSubscription;
    namespace ch = zimp::channel;
    auto refused = [this](const std::string& channel, std::size_t size) { on_refused(channel, size); };
    state_sub_ = std::make_unique<CheckedSubscription<zimp::aliengo_state_t>>(
        lcm_, ch::kAliengoState, [this](const lcm::ReceiveBuffer&, const zimp::aliengo_state_t& m) { on_state(m); }, refused);
    arm_sub_ = keep_latest(ch::kArmState, arm_, refused);
    wrench_sub_ = keep_latest(ch::kWrench, wrench_, refused);
    truth_sub_ = keep_latest(ch::kSimTruth, truth_, refused);
    teleop_sub_ = keep_latest(ch::kTeleop, teleop_, refused);
    terrain_sub_ = keep_latest(ch::kTerrain, terrain_, refused);
  }

 private:
  template <typename T>
  std::unique_ptr<zimp::CheckedSubscription<T>> keep_latest(const char* channel, std::optional<T>& slot,
                                                            typename zimp::CheckedSubscription<T>::OnRefused refused) {
    return std::make_unique<zimp::CheckedSubscription<T>>(
        lcm_, channel, [&slot](const lcm::ReceiveBuffer&, const T& m) { slot = m; }, std::move(refused));
  }

  void on_refused(const std::string& channel, std::size_t size) {
    // Stamped with the last state's time: the node's only clock is its inputs.
    const zimp::event_t e = zimp::controller::make_event(
        state_.event_seq++, last_state_utime_, "message_refused",
        channel + ": " + std::to_string(size) + " bytes that are not one intact message of its type", {},
        static_cast<double>(size));
    lcm_.publish(zimp::channel::kEvent, &e);
  }

  template <typename T>
  static const T* ptr(const std::optional<T>& o) {
    return o ? &*o : nullptr;
  }

  void on_state(const zimp::aliengo_state_t& msg) {
    last_state_utime_ = msg.utime;
    const zimp::controller::ControllerInputs in{&msg,          ptr(arm_),     ptr(wrench_),    ptr(truth_),
                                                ptr(teleop_), ptr(terrain_), last_solve_time_s_};
    last_solve_time_s_.reset();  // each solve's time is given once, to the tick after it
    const auto t0 = std::chrono::steady_clock::now();
    zimp::controller::ControllerOutputs out = zimp::controller::step(params_, state_, in, *solver_);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& e : out.events) lcm_.publish(zimp::channel::kEvent, &e);
    if (out.gait) lcm_.publish(zimp::channel::kGait, &*out.gait);
    if (out.plan) {
      out.plan->solve_time_s = elapsed;  // measured here so that replay reads it as data
      last_solve_time_s_ = elapsed;
      lcm_.publish(zimp::channel::kPlan, &*out.plan);
    }
    lcm_.publish(zimp::channel::kAliengoCommand, &out.command);  // last: in lockstep it releases the sim
  }

  lcm::LCM& lcm_;
  zimp::controller::ControllerParams params_;
  zimp::controller::ControllerState state_;
  std::unique_ptr<zimp::controller::MpcSolver> solver_;  // the one mpc.solver names
  std::optional<zimp::arm_state_t> arm_;
  std::optional<zimp::wrench_t> wrench_;
  std::optional<zimp::sim_truth_t> truth_;
  std::optional<zimp::teleop_t> teleop_;
  std::optional<zimp::terrain_t> terrain_;
  std::int64_t last_state_utime_ = 0;
  std::optional<double> last_solve_time_s_;  // of the solve in the previous tick
  std::unique_ptr<zimp::CheckedSubscription<zimp::aliengo_state_t>> state_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::arm_state_t>> arm_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::wrench_t>> wrench_sub_;
  std::unique_ptr<zimp::CheckedSubscription<zimp::sim_truth_t>> truth_sub_;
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
  app.add_option("--config", config_path, "controller YAML (datasets/configs/controller.yaml)")->required();
  app.add_option("--robot", robot_path, "robot YAML, instead of the one the config names");
  app.add_option("--gait", gait_path, "gait YAML, instead of the one the config names");
  app.add_option("--lcm-url", url, "LCM provider URL")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-controller: " << e.what() << "\n";
    return zimp::kExitBadInput;
  }
  return zimp::run_reporting_errors("zimp-controller", [&] {
    zimp::controller::ControllerParams params = zimp::controller::load_controller_params(config_path, robot_path, gait_path);
    lcm::LCM lcm(url);
    if (!lcm.good()) throw zimp::InputError("--lcm-url '" + url + "': cannot open LCM");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    ControllerNode node(lcm, std::move(params));
    node.subscribe();
    while (g_stop == 0) lcm.handleTimeout(100);
    return zimp::kExitOk;
  });
}
