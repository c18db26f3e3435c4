#include "walk_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "walk_footholds.hpp"
#include "walk_sway.hpp"
#include "zimp/controller/swing.hpp"

namespace zimp::controller {
namespace {

constexpr double kTimeEps = 1e-6;  // s: utime rounding

std::size_t idx(int leg) { return static_cast<std::size_t>(leg); }

}  // namespace

Horizon plan_horizon(const ControllerParams& p, const ControllerState& state, const BodyState& body, const SrbdState& x0,
                     const Disturbance& d, double t) {
  const WalkState& w = state.walk;
  const int n = p.mpc.horizon;
  const double dt = p.mpc.dt;
  const double yaw0 = w.reference_position.z();
  const Vec3 omega_ref(0, 0, w.velocity_command.z());
  const double z_ref = state.ground_height + p.mpc.base_height + p.mpc.com_offset.z();

  // Foot positions as the horizon proceeds: stance feet stay; a swinging foot lands on its
  // foothold; a swing that starts inside the horizon lands on a predicted foothold.
  Feet feet{};
  std::array<double, kNumLegs> swing_seen{};  // start of the last swing placed, per leg
  for (int i = 0; i < kNumLegs; ++i) {
    feet[idx(i)] = w.legs[idx(i)].swinging ? w.legs[idx(i)].foothold : body.foot_world[idx(i)];
    swing_seen[idx(i)] = w.legs[idx(i)].swinging ? leg_timing(p.gait, w.clock, static_cast<Leg>(i), t).swing_start
                                                 : w.early_swing_start[idx(i)].value_or(-std::numeric_limits<double>::infinity());
  }
  const double lead = sway_lead(p, w.velocity_target);
  Vec2 sway = x0.position.head<2>() - w.reference_position.head<2>();
  if (sway.norm() > p.mpc.max_position_lead) sway *= p.mpc.max_position_lead / sway.norm();
  Horizon h;
  for (int k = 0; k < n; ++k) {
    const double tk = t + k * dt;
    const double t_mid = tk + 0.5 * dt;  // a node's contacts are those in the middle of its interval
    SrbdStage st;
    for (int i = 0; i < kNumLegs; ++i) {
      const LegTiming lt = leg_timing(p.gait, w.clock, static_cast<Leg>(i), t_mid);
      st.contact[idx(i)] = lt.contact;
      // Off the schedule (zimp/controller/walk_contacts.hpp): a foot down early is down for the rest of its
      // swing. The first node's forces are the ones applied next (from this tick on, or
      // mpc.apply_after_ticks later), so in it only a foot that is down now carries any: one the schedule lands within the node (its middle is past the
      // touchdown) or a late one would get a share the legs cannot apply, and the plan's ZMP rows a
      // support the feet do not have yet (on rough ground every such landing dipped the margin).
      const auto& early = w.early_swing_start[idx(i)];
      if (!lt.contact && early && lt.swing_start == *early) st.contact[idx(i)] = true;
      if (k == 0 && !w.contacts[idx(i)]) st.contact[idx(i)] = false;
      if (!lt.contact && lt.swing_start > swing_seen[idx(i)] + kTimeEps) {
        swing_seen[idx(i)] = lt.swing_start;
        const double t_td = lt.swing_start + lt.swing_duration;
        const double yaw_td = yaw0 + w.velocity_command.z() * (t_td - t);
        const Vec2 v = world_velocity(w.velocity_command, yaw_td);
        Vec3 base_td = foothold_base(p, w, d);
        base_td.head<2>() += world_velocity(w.velocity_command, yaw0) * (t_td - t);
        feet[idx(i)] = plan_foothold(p, static_cast<Leg>(i), base_td, yaw_td, v, v, state.ground_height, terrain_of(state));
      }
    }
    st.feet = feet;
    const double t_next = (k + 1) * dt;
    const double yaw = yaw0 + w.velocity_command.z() * t_next;
    const Vec2 v_world = world_velocity(w.velocity_command, yaw);
    Vec2 xy = w.reference_position.head<2>() + v_world * t_next;
    // Sway: move the reference CoM so that the static ZMP sits margin inside the coming support
    // (sway_supports, sway_target); the MPC sees it a horizon ahead and shifts the body before
    // the lift-off.
    const double h_com = z_ref - state.ground_height;
    const Vec2 static_cop = xy - (com_for_cop(p, d, xy, h_com) - xy);
    std::vector<SupportPolygon> polys;
    for (const Contacts& c : sway_supports(p, w.clock, feet, st.contact, t_mid, lead)) polys.push_back(support_polygon(feet, c));
    std::erase_if(polys, [](const SupportPolygon& poly) { return poly.vertices.empty(); });
    const Vec2 target = p.mpc.sway_gain * sway_target(p, polys, static_cop);
    // The sway moves from where the body is now toward each node's target with a first-order
    // lag: a smooth reference instead of steps at every change of support.
    sway += (dt / (dt + p.mpc.sway_time_constant_s)) * (target - sway);
    xy += sway;
    st.reference.position = Vec3(xy.x(), xy.y(), z_ref);
    st.reference.rpy = Vec3(0, 0, yaw);
    st.reference.velocity = Vec3(v_world.x(), v_world.y(), 0);
    st.reference.omega = omega_ref;
    st.com_linearisation = k == 0 ? x0.position : h.stages.back().reference.position;
    h.stages.push_back(st);
  }
  return h;
}

}  // namespace zimp::controller
