#include "zimp/controller/walk_contacts.hpp"

namespace zimp::controller {
namespace {

constexpr double kTimeEps = 1e-6;  // s: utime rounding

}  // namespace

Contacts reported_contacts(const aliengo_state_t& s) {
  Contacts c{};
  for (int i = 0; i < kNumLegs; ++i) c[static_cast<std::size_t>(i)] = s.foot_contact[i];
  return c;
}

Contacts sensed_contacts(const ControllerParams& p, WalkState& w, const Contacts& scheduled, const Contacts& reported, double t) {
  Contacts out = scheduled;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto l = static_cast<std::size_t>(i);
    const bool was_down = w.contacts[l];
    if (!scheduled[l]) {
      w.late_since[l].reset();
      const LegTiming lt = leg_timing(p.gait, w.clock, static_cast<Leg>(i), t);
      const bool this_swing_ended_early = w.early_swing_start[l] && *w.early_swing_start[l] == lt.swing_start;
      if (!this_swing_ended_early) w.early_swing_start[l].reset();
      if (!this_swing_ended_early && !was_down && reported[l] && lt.swing_phase >= p.swing.early_touchdown_phase) {
        w.early_swing_start[l] = lt.swing_start;
      }
      out[l] = w.early_swing_start[l].has_value();
      continue;
    }
    w.early_swing_start[l].reset();
    if (was_down || reported[l]) {  // in stance, or down now
      w.late_since[l].reset();
      continue;
    }
    if (!w.late_since[l]) w.late_since[l] = t;  // the schedule's touchdown, the foot not down
    out[l] = t - *w.late_since[l] + kTimeEps >= p.swing.late_touchdown_max_s;
    if (out[l]) w.late_since[l].reset();
  }
  return out;
}

SwingPoint late_reach_point(const ControllerParams& p, const SwingLeg& leg, double since_touchdown_s) {
  SwingPoint end = swing_point(leg.liftoff, leg.foothold, p.gait.swing_apex_m, p.swing.touchdown_depth, 1.0, 1.0);
  end.position.z() -= p.swing.late_reach_speed * since_touchdown_s;
  end.velocity = Vec3(0, 0, -p.swing.late_reach_speed);
  return end;
}

}  // namespace zimp::controller
