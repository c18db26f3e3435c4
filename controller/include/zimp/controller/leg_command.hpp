#pragma once
// One leg's share of an ALIENGO_COMMAND (hip, thigh, calf): the one place a command's joint
// fields are written, whatever the mode (stand, stance, swing, damping).

#include "zimp/aliengo_command_t.hpp"
#include "zimp/core/types.hpp"

namespace zimp::controller {

// The Unitree low-level law per joint: tau = kp (q_des - q) + kd (dq_des - dq) + tau_ff.
struct LegCommand {
  Vec3 q_des = Vec3::Zero();
  Vec3 dq_des = Vec3::Zero();
  Vec3 kp = Vec3::Zero();
  Vec3 kd = Vec3::Zero();
  Vec3 tau_ff = Vec3::Zero();
};

// Writes joints 3 leg .. 3 leg + 2 of `command`.
void set_leg_command(aliengo_command_t& command, Leg leg, const LegCommand& leg_command);

}  // namespace zimp::controller
