// zimp-controller: the LCM shell around controller::step (controller/README.md). It keeps the
// latest message of each input channel, calls step() once per ALIENGO_STATE, times the MPC solve
// (the only clock read, recorded in ZIMP_PLAN.solve_time_s), and publishes what step returns.

#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <optional>

#include "zimp/channels.hpp"
#include "zimp/cli/verb.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/step.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

class ControllerNode {
 public:
  ControllerNode(lcm::LCM& lcm, zimp::controller::ControllerParams params) : lcm_(lcm), params_(std::move(params)) {}

  void subscribe() {
    lcm_.subscribe(zimp::channel::kAliengoState, &ControllerNode::on_state, this);
    lcm_.subscribe(zimp::channel::kArmState, &ControllerNode::keep<zimp::arm_state_t, &ControllerNode::arm_>, this);
    lcm_.subscribe(zimp::channel::kWrench, &ControllerNode::keep<zimp::wrench_t, &ControllerNode::wrench_>, this);
    lcm_.subscribe(zimp::channel::kSimTruth, &ControllerNode::keep<zimp::sim_truth_t, &ControllerNode::truth_>, this);
    lcm_.subscribe(zimp::channel::kTeleop, &ControllerNode::keep<zimp::teleop_t, &ControllerNode::teleop_>, this);
    lcm_.subscribe(zimp::channel::kTerrain, &ControllerNode::keep<zimp::terrain_t, &ControllerNode::terrain_>, this);
  }

 private:
  template <typename T, std::optional<T> ControllerNode::*Slot>
  void keep(const lcm::ReceiveBuffer*, const std::string&, const T* msg) {
    this->*Slot = *msg;
  }

  template <typename T>
  static const T* ptr(const std::optional<T>& o) {
    return o ? &*o : nullptr;
  }

  void on_state(const lcm::ReceiveBuffer*, const std::string&, const zimp::aliengo_state_t* msg) {
    const zimp::controller::ControllerInputs in{msg, ptr(arm_), ptr(wrench_), ptr(truth_), ptr(teleop_), ptr(terrain_)};
    const auto t0 = std::chrono::steady_clock::now();
    zimp::controller::ControllerOutputs out = zimp::controller::step(params_, state_, in, solver_);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& e : out.events) lcm_.publish(zimp::channel::kEvent, &e);
    if (out.gait) lcm_.publish(zimp::channel::kGait, &*out.gait);
    if (out.plan) {
      out.plan->solve_time_s = elapsed;  // measured here so that replay reads it as data
      lcm_.publish(zimp::channel::kPlan, &*out.plan);
    }
    lcm_.publish(zimp::channel::kAliengoCommand, &out.command);  // last: in lockstep it releases the sim
  }

  lcm::LCM& lcm_;
  zimp::controller::ControllerParams params_;
  zimp::controller::ControllerState state_;
  zimp::controller::IpoptMpcSolver solver_;
  std::optional<zimp::arm_state_t> arm_;
  std::optional<zimp::wrench_t> wrench_;
  std::optional<zimp::sim_truth_t> truth_;
  std::optional<zimp::teleop_t> teleop_;
  std::optional<zimp::terrain_t> terrain_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "zimp-controller: crawl gaits and the nominal SRBD MPC with the ZMP constraint. Answers every ALIENGO_STATE "
      "with one ALIENGO_COMMAND; publishes ZIMP_PLAN at each MPC update, ZIMP_GAIT on contact changes and "
      "ZIMP_EVENT on safe-mode entry. See controller/README.md."};
  std::string config_path, robot_path, gait_path, url;
  app.add_option("--config", config_path, "controller YAML (datasets/configs/controller.yaml)")->required();
  app.add_option("--robot", robot_path, "robot YAML, instead of the one the config names");
  app.add_option("--gait", gait_path, "gait YAML, instead of the one the config names");
  app.add_option("--lcm-url", url, "LCM provider URL (default: LCM's own default)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "zimp-controller: " << e.what() << "\n";
    return zimp::cli::kExitBadInput;
  }
  try {
    zimp::controller::ControllerParams params = zimp::controller::load_controller_params(config_path, robot_path, gait_path);
    lcm::LCM lcm(url);
    if (!lcm.good()) {
      std::cerr << "zimp-controller: --lcm-url '" << url << "': cannot open LCM\n";
      return zimp::cli::kExitBadInput;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    ControllerNode node(lcm, std::move(params));
    node.subscribe();
    while (g_stop == 0) lcm.handleTimeout(100);
    return zimp::cli::kExitOk;
  } catch (const zimp::cli::InputError& e) {
    std::cerr << e.what() << "\n";
    return zimp::cli::kExitBadInput;
  }
}
