#pragma once
// A joint PD toward the standing pose with the static leg torques as feed-forward: the plant's
// own scaffolding (standing tests, ZMP vs centre of pressure, tf-validate, benchmarks, and
// `zimp session` while no controller binary exists). It is not the controller (controller/
// owns that).

#include "zimp/sim/plant.hpp"

namespace zimp::sim {

struct StandingGains {
  double kp = 250.0;  // N m/rad
  double kd = 8.0;    // N m s/rad
};

// PD toward robot.standing_joints. The feed-forward is -J^T f for vertical foot forces that
// carry the whole plant's weight (robot, arm, payload) at its standing CoM, shared front/hind
// by the lever rule and equally left/right, so the PD has no steady error to make up.
JointCommand standing_pd_command(const Plant& plant, StandingGains gains = {});

}  // namespace zimp::sim
