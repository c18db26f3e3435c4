#pragma once
// The base's position and velocity from what the robot measures (the robot has no ground truth):
// a linear Kalman filter over the base position and velocity and the four feet's positions, all in
// the world frame (Bledt et al., "MIT Cheetah 3", IROS 2018). The IMU's specific force, turned to
// the world by the IMU's orientation, drives the prediction; each foot in contact (its force
// sensor above `contact_force_n`) gives three measurements: the foot's position relative to the
// base from the leg's kinematics, its velocity (zero on the ground: -v = R (J dq + w x r)) and its
// height on the ground plane. A foot in the air is free (its process noise is large), so a step
// moves it without pulling the base.
//
// Parameters, state and the step apart (controller/step.hpp's pattern); the same inputs give the
// same bits; time comes from the states' utime. The bridge runs it on every ALIENGO_STATE and
// publishes the state with `base_source = BASE_FROM_ESTIMATOR`.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "zimp/aliengo_state_t.hpp"
#include "zimp/core/params.hpp"

namespace zimp::deploy {

struct EstimatorParams {
  RobotParams robot;
  double contact_force_n{};        // a foot force above this is a contact
  double accel_noise{};            // m/s^2 / sqrt(Hz): the IMU's, in the velocity's process noise
  double position_noise{};         // m / sqrt(s): the base position's process noise
  double stance_foot_noise{};      // m / sqrt(s): a foot on the ground slips this much
  double swing_foot_noise{};       // m / sqrt(s): a foot in the air is free
  double kinematics_noise{};       // m: the legs' forward kinematics
  double foot_velocity_noise{};    // m/s: a foot on the ground moves this much (rolling, impacts)
  double foot_height_noise{};      // m: how far the ground is from the plane z = ground_height
  double ground_height{};          // m
};

// The `estimator:` section of a YAML file; unknown keys are errors naming the file and key.
EstimatorParams parse_estimator_config(const std::string& yaml_text, const std::string& source, const RobotParams& robot);

using EstimatorVector = Eigen::Matrix<double, 18, 1>;
using EstimatorMatrix = Eigen::Matrix<double, 18, 18>;

struct EstimatorState {
  bool running = false;  // false: the next good state starts the filter from the legs
  int64_t last_utime = 0;
  EstimatorVector x = EstimatorVector::Zero();  // p, v, the four feet (world)
  EstimatorMatrix covariance = EstimatorMatrix::Zero();
};

struct EstimatorOutput {
  Vec3 position = Vec3::Zero();  // base, world, m
  Vec3 velocity = Vec3::Zero();  // base, world, m/s
  Vec3 position_std = Vec3::Zero();
  int feet_in_contact = 0;
};

// One step per state. nullopt (and the filter starts again at the next good state) for a state
// with a non-finite sensor field, a non-unit IMU quaternion or a utime not after the last.
// `start_position` places the base at the filter's start (x, y; z comes from the legs).
std::optional<EstimatorOutput> estimator_step(const EstimatorParams& p, EstimatorState& s, const aliengo_state_t& sensors,
                                              const Vec3& start_position = Vec3::Zero());

// The state with its base fields from the estimate: position, velocity, orientation (the IMU's),
// angular velocity (the gyro), base_source BASE_FROM_ESTIMATOR.
aliengo_state_t with_estimate(const aliengo_state_t& sensors, const EstimatorOutput& e);

}  // namespace zimp::deploy
