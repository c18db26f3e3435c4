#pragma once
// Walking, stage 4: leg commands. A stance leg maps its planned ground force to joint torques
// (tau = -J^T f); a swing leg follows its foot trajectory by inverse kinematics and joint PD.

#include "zimp/controller/body_state.hpp"
#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/leg_command.hpp"
#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/controller/swing.hpp"

namespace zimp::controller {

LegCommand stance_leg_command(const ControllerParams& p, const BodyState& body, Leg leg, const Vec3& force_world);

// Joint targets for the foot at `target` (world). Out of reach (the body moved away): the
// nearest reachable point on the way to it.
LegCommand swing_leg_command(const ControllerParams& p, const BodyState& body, Leg leg, const SwingPoint& target);

// The weight split evenly over the feet in contact: what the robot does without a plan.
Eigen::VectorXd static_forces(const ControllerParams& p, const Disturbance& d, const Contacts& contact);

}  // namespace zimp::controller
