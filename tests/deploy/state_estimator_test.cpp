// The bridge's state estimator (deploy/state_estimator.hpp) on the MuJoCo plant, standing and
// walking, against the plant's true base position and velocity (what zimp-sim puts in
// ALIENGO_STATE with BASE_FROM_SIMULATOR), the sensors noise-free and then noisy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "zimp/common/config_files.hpp"
#include "zimp/common/files.hpp"
#include "zimp/controller/node.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/core/config.hpp"
#include "zimp/deploy/state_estimator.hpp"
#include "zimp/sim/scenario.hpp"
#include "zimp/sim/sim_node.hpp"

namespace zimp::test {
namespace {

std::string config(const std::string& name) { return std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name; }

deploy::EstimatorParams stock_estimator() {
  return deploy::parse_estimator_config(read_text_file(config("estimator.yaml")), "estimator.yaml",
                                        load_robot_config(config("aliengo.yaml")));
}

struct Errors {
  double rms_position = 0, rms_velocity = 0, max_drift_xy = 0;
  double travelled = 0;
};

Errors run(double speed, const std::string& noise) {
  // A folder per test: ctest runs them at once, each with its own scenario.
  const std::string dir = ::testing::TempDir() + "estimator_plant/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const std::string gait = config("gait_back_diagonal_crawl_df08.yaml");
  std::ofstream(dir + "/s.yaml") << "scenario:\n  name: estimator\n  robot: " << config("aliengo.yaml") << "\n  arm: "
                                 << config("arm.yaml") << "\n  controller: " << config("controller.yaml") << "\n  gait: " << gait
                                 << "\n  payload: 2.0\n  regime: cd\n  forward_speed: " << speed
                                 << "\n  walk_start: 1.0\n  duration: 8.0\n  timing: lockstep\n  noise: " << noise << "\n";
  const sim::Scenario scenario = sim::load_scenario(dir + "/s.yaml");
  const sim::SimNode node(scenario);
  sim::SimNodeState st = sim::make_node_state(node);
  controller::ControllerNode ctl(controller::load_controller_params(config("controller.yaml"), "", gait));
  const deploy::EstimatorParams ep = stock_estimator();
  deploy::EstimatorState es;
  Errors e;
  double sum_p = 0, sum_v = 0;
  int n = 0;
  Vec3 start = Vec3::Zero();
  for (;;) {
    const sim::SimOutputs out = sim::sim_node_observe(node, st);
    for (const terrain_t& t : out.terrain) ctl.on_terrain(t);
    for (const teleop_t& t : out.teleop) ctl.on_teleop(t);
    ctl.on_arm(out.arm);
    const Vec3 truth_p(out.state.base_position[0], out.state.base_position[1], out.state.base_position[2]);
    const Vec3 truth_v(out.state.base_linear_velocity[0], out.state.base_linear_velocity[1], out.state.base_linear_velocity[2]);
    if (!es.running) start = truth_p;  // the estimate starts where the robot is (x, y)
    const auto est = deploy::estimator_step(ep, es, out.state, start);
    EXPECT_TRUE(est) << "at " << out.state.utime;
    if (est && out.state.utime > 500000) {  // after the stand-up's first half second
      sum_p += (est->position - truth_p).squaredNorm();
      sum_v += (est->velocity - truth_v).squaredNorm();
      ++n;
      e.max_drift_xy = std::max(e.max_drift_xy, (est->position - truth_p).head<2>().norm());
    }
    e.travelled = (truth_p - start).head<2>().norm();
    const aliengo_command_t command = ctl.on_state(out.state).command;  // the controller on the true state
    std::vector<event_t> events;
    sim::sim_node_accept_command(node, st, command, events);
    if (sim::sim_node_done(node, st)) break;
    sim::sim_node_advance(node, st);
  }
  EXPECT_FALSE(st.fell);
  e.rms_position = std::sqrt(sum_p / std::max(1, n));
  e.rms_velocity = std::sqrt(sum_v / std::max(1, n));
  std::printf("estimator vs truth (%.1f m/s, noise %s): position %.4f m RMS (xy drift up to %.4f m over %.2f m), velocity %.4f m/s RMS\n",
              speed, noise.c_str(), e.rms_position, e.max_drift_xy, e.travelled, e.rms_velocity);
  return e;
}

const std::string kNoiseFree = "{seed: 1, joint_position: 0.0, joint_velocity: 0.0, gyro: 0.0, accelerometer: 0.0}";
const std::string kNoisy = "{seed: 1, joint_position: 0.001, joint_velocity: 0.02, gyro: 0.005, accelerometer: 0.1}";

TEST(StateEstimator, StandingStaysPut) {
  const Errors e = run(0.0, kNoiseFree);
  EXPECT_LT(e.rms_position, 0.005);  // measured 0.0012 m
  EXPECT_LT(e.rms_velocity, 0.005);  // measured 0.0006 m/s
}

TEST(StateEstimator, TracksAWalk) {
  const Errors e = run(0.1, kNoiseFree);
  EXPECT_GT(e.travelled, 0.4);
  EXPECT_LT(e.rms_position, 0.04);   // measured 0.016 m (leg odometry drifts: 3 cm in x, y over 0.53 m)
  EXPECT_LT(e.rms_velocity, 0.035);  // measured 0.017 m/s
}

TEST(StateEstimator, TracksAWalkWithSensorNoise) {
  const Errors e = run(0.1, kNoisy);
  EXPECT_LT(e.rms_position, 0.04);   // measured 0.016 m
  EXPECT_LT(e.rms_velocity, 0.035);  // measured 0.017 m/s
}

TEST(StateEstimator, BadStatesGiveNoEstimateAndRestart) {
  const deploy::EstimatorParams ep = stock_estimator();
  deploy::EstimatorState es;
  aliengo_state_t s{};
  s.imu_orientation[0] = 1;
  s.imu_accel[2] = kGravity;
  s.utime = 1000;
  ASSERT_TRUE(deploy::estimator_step(ep, es, s));
  s.utime = 3000;
  s.imu_gyro[1] = std::nan("");
  EXPECT_FALSE(deploy::estimator_step(ep, es, s));
  EXPECT_FALSE(es.running);
  s.imu_gyro[1] = 0;
  s.utime = 2000;  // back in time is fine after a restart: the filter starts again
  EXPECT_TRUE(deploy::estimator_step(ep, es, s));
  EXPECT_FALSE(deploy::estimator_step(ep, es, s));  // the same utime twice
}

TEST(StateEstimator, ConfigRejectsUnknownKeys) {
  const std::string text = read_text_file(config("estimator.yaml")) + "  kinematic_noise: 0.01\n";
  try {
    deploy::parse_estimator_config(text, "e.yaml", load_robot_config(config("aliengo.yaml")));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("e.yaml: estimator.kinematic_noise: unknown key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zimp::test
