#pragma once
// Walking, stage 1: the contacts a tick acts on. The gait schedules them; the feet report them
// (ALIENGO_STATE.foot_contact: the foot force sensors on the robot, the contact force in the
// sim). Where the two disagree at a touchdown, the feet win for a while:
//   - early: a swinging foot that is down past `swing.early_touchdown_phase` of its swing is in
//     stance from then on (it stops pushing into the ground and may carry load);
//   - late: a foot that is not down when its swing ends keeps reaching down at
//     `swing.late_reach_speed` and carries no load, until it is down or
//     `swing.late_touchdown_max_s` has passed (a sensor that never reports contact must not
//     stop the gait).
// A stance foot stays in stance whatever it reports (a bounce is not a lift-off), and a lift-off
// is the schedule's.

#include "zimp/controller/srbd_mpc.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/controller/swing.hpp"

namespace zimp::controller {

// The feet's own contact flags in the state.
Contacts reported_contacts(const aliengo_state_t& s);

// The contacts at time t from the schedule's and the feet's, against the last tick's
// (w.contacts); keeps the early and late touchdowns in w.early_swing_start and w.late_since.
Contacts sensed_contacts(const ControllerParams& p, WalkState& w, const Contacts& scheduled, const Contacts& reported, double t);

// Where a late foot reaches: its swing's end, lowered by the reach since the scheduled touchdown.
SwingPoint late_reach_point(const ControllerParams& p, const SwingLeg& leg, double since_touchdown_s);

}  // namespace zimp::controller
