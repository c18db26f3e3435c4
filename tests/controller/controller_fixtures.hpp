#pragma once
// Stock controller parameters and synthetic robot states for the controller tests.

#include <string>

#include "zimp/controller/body_state.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::test {

inline std::string stock_config(const std::string& name) { return std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/" + name; }

inline controller::ControllerParams stock_controller(const std::string& gait = "gait_back_diagonal_crawl_df07.yaml") {
  return controller::load_controller_params(stock_config("controller.yaml"), "", stock_config(gait));
}

// The robot standing still in its standing pose with the feet on the ground z = 0, at `utime`.
inline aliengo_state_t standing_state(const RobotParams& robot, int64_t seq, int64_t utime) {
  aliengo_state_t s{};
  s.utime = utime;
  s.seq = seq;
  const double foot_z = leg_foot_position(robot, Leg::FR, robot.standing_joints).z();
  s.base_position[2] = -foot_z + robot.foot_radius;
  s.base_orientation[0] = 1.0;
  s.imu_orientation[0] = 1.0;
  for (int i = 0; i < 12; ++i) s.q[i] = robot.standing_joints[i % 3];
  for (int l = 0; l < 4; ++l) s.foot_contact[l] = 1;
  s.n_inputs = 0;
  return s;
}

}  // namespace zimp::test
