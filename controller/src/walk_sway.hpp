#pragma once
// Walking, stage 1: the sway. Where the reference CoM moves so that the static ZMP (gravity plus
// the arm's wrench) sits inside the support the robot is about to stand on.

#include <vector>

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/gait.hpp"
#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/core/support_polygon.hpp"

namespace zimp::controller {

// The supports the sway reference aims the static ZMP into, for a node at time t with contacts
// `now` (one support, or the two three-foot supports around a two-leg segment): the feet that
// stay down for `lead_s` (mpc.sway_lead_s, or sway_lead_turn_s: sway_lead).
std::vector<Contacts> sway_supports(const ControllerParams& p, const GaitClock& clock, const Feet& feet,
                                    const Contacts& now, double t, double lead_s);

// The sway's lead for a velocity command (forward, lateral, yaw rate).
double sway_lead(const ControllerParams& p, const Vec3& velocity_target);

// How far to move the CoM so that the static ZMP, now at `static_cop`, sits inside `polys`.
Vec2 sway_target(const ControllerParams& p, const std::vector<SupportPolygon>& polys, const Vec2& static_cop);

// Where the CoM sits so that the static centre of pressure (gravity plus the disturbance) is at
// `cop`, for a CoM `height` above the ground: the moment balance about the CoM.
Vec2 com_for_cop(const ControllerParams& p, const Disturbance& d, const Vec2& cop, double height);

// Where the static ZMP sits relative to the CoM under gravity and the disturbance (the arm and
// payload pull it forward, 8 cm with 2 kg).
Vec2 static_zmp_offset(const ControllerParams& p, const Disturbance& d);

}  // namespace zimp::controller
