#pragma once
// Walking, stage 2: footholds. Lift-offs and touchdowns of the gait, and where each swing lands
// (swing.hpp has the Raibert rule and the swing trajectory; this is their use in the tick).

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/controller/step.hpp"

namespace zimp::controller {

// A base-frame velocity command (forward, lateral) in the world at heading `yaw`.
inline Vec2 world_velocity(const Vec3& command_base, double yaw) { return Eigen::Rotation2Dd(yaw) * command_base.head<2>(); }

inline const TerrainMap* terrain_of(const ControllerState& state) { return state.terrain ? &*state.terrain : nullptr; }

// The base position footholds are placed from: the position reference (which integrates the
// commanded velocity, without the sway) less the CoM offset, moved by a share of the static ZMP
// offset so that the feet surround the ZMP rather than the trunk (the front legs would otherwise
// carry the payload alone). Not the swayed body: each step would ratchet the feet ahead of a body
// that keeps shifting back over them.
Vec3 foothold_base(const ControllerParams& p, const WalkState& w, const Disturbance& d);

// Where the hip of `leg` will be at time t_td by the current plan (the swayed body, which the
// foothold must stay within reach of), else by the body now.
Vec2 predicted_hip(const ControllerParams& p, const WalkState& w, const BodyState& body, Leg leg, double t_td);

// The gait's lift-offs and touchdowns at time t: a leg that lifts off gets its foothold, one that
// touches down stops swinging. True when the contact set changed since the last tick.
bool update_swing_legs(const ControllerParams& p, ControllerState& state, const BodyState& body, const Disturbance& d,
                       const Contacts& contact, double t);

}  // namespace zimp::controller
