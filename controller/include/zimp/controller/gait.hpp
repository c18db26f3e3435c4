#pragma once
// Periodic crawl gaits as a pure function of time: which feet are down, how far each swing is.
//
// One gait cycle lasts 1 / step_frequency_hz (2 s at 0.5 Hz). Each leg lifts off once per cycle at
// its phase offset and swings for (1 - duty_factor) of the cycle. Lift-offs are a quarter cycle
// apart, so at duty 0.7 a swing (0.6 s) outlasts the spacing (0.5 s) and two legs swing together for
// 0.1 s (the support is the segment between the other two feet); at duty 0.8 one leg swings at a time
// with 0.1 s of four-foot support between swings (reference/aliengo.md).
//
// Smooth start and stop: the gait clock starts at `start_time`; a leg swings for the first time at
// its own offset after that (all four feet are down before), and no swing starts after
// `stop_time` (swings in progress finish), so the robot goes from and back to four-foot stance.

#include <array>
#include <limits>

#include "zimp/core/params.hpp"

namespace zimp::controller {

using Contacts = std::array<bool, kNumLegs>;

// Which way the crawl steps: its leg sequence is the forward one as seen in the direction of
// travel (gait_phase_offsets). With the forward order, walking backward fell 1.5 s after the
// first lift-off and sideways 2.9 s, with or without a payload.
enum class StepDirection { Forward, Backward, Left, Right };

// Lift-off phase of each leg in FR, FL, RR, RL order (paper: LF=FL, RF=FR, LH=RL, RH=RR).
// back-diagonal LF, RH, RF, LH: FL 0, RR 1/4, FR 1/2, RL 3/4.
// circular      LF, RF, RH, LH: FL 0, FR 1/4, RR 1/2, RL 3/4.
// Other directions relabel the legs as seen in the direction of travel: backward mirrors front
// and rear (back-diagonal LH, RF, RH, LF), left turns the robot a quarter (its left legs lead:
// LH, RF, LF, RH), right the other way (RF, LH, RH, LF).
std::array<double, kNumLegs> gait_phase_offsets(GaitType type, StepDirection direction = StepDirection::Forward);

// Whether two legs are ever in the air at once: a crawl's four swings, a quarter cycle apart,
// overlap below duty 0.75 (duty 0.7: four two-leg phases of 0.1 s a cycle).
bool has_two_leg_phases(const GaitParams& gait);

struct GaitClock {
  double start_time = std::numeric_limits<double>::infinity();  // s; infinity: standing
  double stop_time = std::numeric_limits<double>::infinity();   // s; no lift-off after this
  StepDirection direction = StepDirection::Forward;
};

struct LegTiming {
  bool contact = true;
  double swing_phase = 0.0;     // 0 at lift-off, 1 at touchdown; 0 in stance
  double swing_start = 0.0;     // s, the current swing's lift-off time (valid in swing)
  double swing_duration = 0.0;  // s
};

LegTiming leg_timing(const GaitParams& gait, const GaitClock& clock, Leg leg, double t);
Contacts contacts_at(const GaitParams& gait, const GaitClock& clock, double t);
// Cycle phase in [0, 1) at t (0 before the start).
double gait_phase(const GaitParams& gait, const GaitClock& clock, double t);
// The next lift-off of `leg` at or after t (infinity if none before stop_time).
double next_liftoff(const GaitParams& gait, const GaitClock& clock, Leg leg, double t);
// True once the gait was stopped and every swing has ended: the robot stands on four feet.
bool gait_finished(const GaitParams& gait, const GaitClock& clock, double t);

}  // namespace zimp::controller
