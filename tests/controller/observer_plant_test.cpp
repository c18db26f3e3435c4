// The observer against the MuJoCo plant's truth (SIM_TRUTH.ee_force, what the sim pushes the
// end-effector with): the robot standing, then walking, under the Table I pulses, the sim's
// sensors noise-free; the controller node holds the robot as zimp session runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "controller_fixtures.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/controller/observer.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

namespace zimp::test {
namespace {

struct ObserverErrors {
  double rms_in_pulses = 0.0;   // N, over the pulses' last 0.1 s
  double rms_between = 0.0;     // N, 0.3 s after a pulse until the next one starts
  double peak_true = 0.0;       // N
  int samples_in = 0, samples_between = 0;
};

ObserverErrors run(const std::string& gait, double forward_speed) {
  const std::string dir = ::testing::TempDir() + "observer_plant";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << "scenario:\n  name: observer\n  robot: " << stock_config("aliengo.yaml") << "\n  arm: "
                      << stock_config("arm.yaml") << "\n  controller: " << stock_config("controller.yaml")
                      << "\n  gait: " << stock_config(gait) << "\n  payload: 2.0\n  regime: cd\n  forward_speed: "
                      << forward_speed << "\n  walk_start: 0.5\n  duration: 6.0\n  timing: lockstep\n"
                      << "  disturbances:\n    - {type: impulse_train, start: 2.0, amplitude: 30.0, count: 3, pulse_width: 0.2, "
                         "period: 1.2, direction: [1, 0, 0]}\n"
                      << "  noise: {seed: 1, joint_position: 0.0, joint_velocity: 0.0, gyro: 0.0, accelerometer: 0.0}\n";
  const sim::Scenario scenario = sim::load_scenario(path);
  const sim::SimNode node(scenario);
  sim::SimNodeState st = sim::make_node_state(node);
  controller::ControllerNode ctl(controller::load_controller_params(stock_config("controller.yaml"), "", stock_config(gait)));
  const controller::ObserverParams op = controller::load_observer_params(stock_config("observer.yaml"), "", 2.0, "cd");
  controller::ObserverState os;
  ObserverErrors e;
  double sum_in = 0, sum_between = 0;
  for (;;) {
    const sim::SimOutputs out = sim::sim_node_observe(node, st);
    for (const terrain_t& t : out.terrain) ctl.on_terrain(t);
    for (const teleop_t& t : out.teleop) ctl.on_teleop(t);
    ctl.on_arm(out.arm);
    const controller::ObserverOutputs w = controller::observer_step(op, os, {&out.state, &out.arm});
    EXPECT_TRUE(w.wrench) << "at " << out.state.utime;
    if (w.wrench) {
      ctl.on_wrench(*w.wrench);
      const double t = 1e-6 * static_cast<double>(out.state.utime);
      const Vec3 truth(out.truth.ee_force[0], out.truth.ee_force[1], out.truth.ee_force[2]);
      const double err = (Vec3(w.wrench->force[0], w.wrench->force[1], w.wrench->force[2]) - truth).norm();
      e.peak_true = std::max(e.peak_true, truth.norm());
      const double since = std::fmod(t - 2.0, 1.2);
      if (t > 2.0 && t < 2.0 + 3 * 1.2) {
        if (since >= 0.1 && since < 0.2) {
          sum_in += err * err;
          ++e.samples_in;
        } else if (since >= 0.5) {
          sum_between += err * err;
          ++e.samples_between;
        }
      }
    }
    const aliengo_command_t command = ctl.on_state(out.state).command;
    std::vector<event_t> events;
    sim::sim_node_accept_command(node, st, command, events);
    if (sim::sim_node_done(node, st)) break;
    sim::sim_node_advance(node, st);
  }
  EXPECT_FALSE(st.fell);
  e.rms_in_pulses = std::sqrt(sum_in / std::max(1, e.samples_in));
  e.rms_between = std::sqrt(sum_between / std::max(1, e.samples_between));
  std::printf("observer vs truth (%s, %.1f m/s): in pulses %.2f N RMS (%d samples), between %.2f N RMS, peak true %.1f N\n",
              gait.c_str(), forward_speed, e.rms_in_pulses, e.samples_in, e.rms_between, e.peak_true);
  return e;
}

TEST(ObserverOnThePlant, FindsThePulsesWhileStanding) {
  const ObserverErrors e = run("gait_back_diagonal_crawl_df08.yaml", 0.0);
  EXPECT_NEAR(e.peak_true, 30.0, 1e-6);
  EXPECT_GT(e.samples_in, 100);
  EXPECT_LT(e.rms_in_pulses, 1.5);  // measured 0.75 N: 2.5 % of the pulse
  EXPECT_LT(e.rms_between, 0.5);    // measured 0.17 N
}

TEST(ObserverOnThePlant, FindsThePulsesWhileWalking) {
  const ObserverErrors e = run("gait_back_diagonal_crawl_df08.yaml", 0.1);
  EXPECT_GT(e.samples_in, 100);
  // Measured 1.26 and 0.93 N (controller/README.md "The observer"): the base's angular
  // acceleration and the arm's coupling to the base's rotation are not in the model, and every
  // touchdown shakes the trunk.
  EXPECT_LT(e.rms_in_pulses, 3.5);
  EXPECT_LT(e.rms_between, 4.0);
}

}  // namespace
}  // namespace zimp::test
