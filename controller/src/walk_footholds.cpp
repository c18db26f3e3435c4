#include "walk_footholds.hpp"

#include <algorithm>
#include <cmath>

#include "walk_sway.hpp"
#include "zimp/controller/swing.hpp"

namespace zimp::controller {
namespace {

std::size_t idx(int leg) { return static_cast<std::size_t>(leg); }

}  // namespace

Vec3 foothold_base(const ControllerParams& p, const WalkState& w, const Disturbance& d) {
  const Vec2 offset = Eigen::Rotation2Dd(w.reference_position.z()) * p.mpc.com_offset.head<2>();
  const Vec2 xy = w.reference_position.head<2>() - offset + p.swing.foothold_zmp_shift * static_zmp_offset(p, d);
  return {xy.x(), xy.y(), 0.0};
}

Vec2 predicted_hip(const ControllerParams& p, const WalkState& w, const BodyState& body, Leg leg, double t_td) {
  Vec3 com = body.position + body.rotation * p.mpc.com_offset;
  double yaw = body.rpy.z();
  if (w.plan.valid && !w.plan.trajectory.x.empty()) {
    const int n = static_cast<int>(w.plan.trajectory.x.size());
    const int k = std::clamp(static_cast<int>(std::lround((t_td - w.plan.time) / p.mpc.dt)) - 1, 0, n - 1);
    const Eigen::VectorXd& x = w.plan.trajectory.x[static_cast<std::size_t>(k)];
    com = x.segment<3>(0);
    yaw = x[5];
  }
  const Eigen::Rotation2Dd rz(yaw);
  return com.head<2>() - rz * p.mpc.com_offset.head<2>() + rz * nominal_foot_base(p, leg).head<2>();
}

bool update_swing_legs(const ControllerParams& p, ControllerState& state, const BodyState& body, const Disturbance& d,
                       const Contacts& contact, double t) {
  WalkState& w = state.walk;
  bool changed = false;
  for (int i = 0; i < kNumLegs; ++i) {
    SwingLeg& leg = w.legs[idx(i)];
    if (contact[idx(i)] == w.contacts[idx(i)]) continue;
    changed = true;
    if (!contact[idx(i)]) {
      const LegTiming lt = leg_timing(p.gait, w.clock, static_cast<Leg>(i), t);
      const double remaining = lt.swing_duration * (1 - lt.swing_phase);
      const double yaw_td = w.reference_position.z() + w.velocity_command.z() * remaining;
      Vec3 base_td = foothold_base(p, w, d);
      base_td.head<2>() += world_velocity(w.velocity_command, w.reference_position.z()) * remaining;
      leg.swinging = true;
      leg.liftoff = body.foot_world[idx(i)];
      leg.foothold = plan_foothold(p, static_cast<Leg>(i), base_td, yaw_td, world_velocity(w.velocity_command, yaw_td),
                                   body.velocity.head<2>(), state.ground_height, terrain_of(state));
      leg.foothold = clamp_to_reach(leg.foothold, predicted_hip(p, w, body, static_cast<Leg>(i), t + remaining),
                                    p.swing.max_reach);
    } else {
      leg.swinging = false;
    }
  }
  return changed;
}

}  // namespace zimp::controller
