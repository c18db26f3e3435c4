#include "zimp/controller/gait.hpp"

#include <cmath>

namespace zimp::controller {
namespace {
constexpr double kEps = 1e-9;
}  // namespace

std::array<double, kNumLegs> gait_phase_offsets(GaitType type, StepDirection direction) {
  std::array<double, kNumLegs> forward{0.0, 0.0, 0.0, 0.0};
  switch (type) {
    case GaitType::BackDiagonalCrawl: forward = {0.5, 0.0, 0.25, 0.75}; break;
    case GaitType::CircularCrawl: forward = {0.25, 0.0, 0.5, 0.75}; break;
    case GaitType::Stand: return forward;
  }
  // seen_as[b]: the leg (FR, FL, RR, RL) body leg b is as seen in the direction of travel.
  std::array<std::size_t, kNumLegs> seen_as{0, 1, 2, 3};
  switch (direction) {
    case StepDirection::Forward: return forward;
    case StepDirection::Backward: seen_as = {2, 3, 0, 1}; break;  // front <-> rear
    case StepDirection::Left: seen_as = {2, 0, 3, 1}; break;      // FR is RR, FL is FR, RR is RL, RL is FL
    case StepDirection::Right: seen_as = {1, 3, 0, 2}; break;     // FR is FL, FL is RL, RR is FR, RL is RR
  }
  std::array<double, kNumLegs> offsets{};
  for (std::size_t b = 0; b < kNumLegs; ++b) offsets[b] = forward[seen_as[b]];
  return offsets;
}

LegTiming leg_timing(const GaitParams& gait, const GaitClock& clock, Leg leg, double t) {
  LegTiming out;
  if (gait.type == GaitType::Stand || !(t >= clock.start_time)) return out;
  const double period = 1.0 / gait.step_frequency_hz;
  const double offset = gait_phase_offsets(gait.type, clock.direction)[static_cast<std::size_t>(leg)];
  // Cycles since this leg's first lift-off; the swing of cycle n starts at start + (offset + n) period.
  // kEps: a lift-off time computed from microsecond utimes lands on its boundary, not just before.
  const double u = (t - clock.start_time) / period - offset + kEps;
  if (u < 0) return out;
  const double n = std::floor(u);
  const double swing_fraction = 1.0 - gait.duty_factor;
  const double lift_off = clock.start_time + (offset + n) * period;
  if (u - n >= swing_fraction || lift_off > clock.stop_time) return out;
  out.contact = false;
  out.swing_duration = swing_fraction * period;
  out.swing_start = lift_off;
  out.swing_phase = (u - n) / swing_fraction;
  return out;
}

bool has_two_leg_phases(const GaitParams& gait) {
  constexpr double kDutyEps = 1e-9;
  return gait.type != GaitType::Stand && gait.duty_factor < 0.75 - kDutyEps;
}

Contacts contacts_at(const GaitParams& gait, const GaitClock& clock, double t) {
  Contacts c{};
  for (int i = 0; i < kNumLegs; ++i) c[static_cast<std::size_t>(i)] = leg_timing(gait, clock, static_cast<Leg>(i), t).contact;
  return c;
}

double gait_phase(const GaitParams& gait, const GaitClock& clock, double t) {
  if (gait.type == GaitType::Stand || !(t >= clock.start_time)) return 0.0;
  const double u = (t - clock.start_time) * gait.step_frequency_hz;
  return u - std::floor(u);
}

double next_liftoff(const GaitParams& gait, const GaitClock& clock, Leg leg, double t) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  if (gait.type == GaitType::Stand || !std::isfinite(clock.start_time)) return kNever;
  const double period = 1.0 / gait.step_frequency_hz;
  const double offset = gait_phase_offsets(gait.type, clock.direction)[static_cast<std::size_t>(leg)];
  const double u = std::max(0.0, (t - clock.start_time) / period - offset - kEps);
  const double lift_off = clock.start_time + (offset + std::ceil(u)) * period;
  return lift_off > clock.stop_time ? kNever : lift_off;
}

bool gait_finished(const GaitParams& gait, const GaitClock& clock, double t) {
  if (!std::isfinite(clock.stop_time) || t < clock.stop_time) return false;
  const Contacts c = contacts_at(gait, clock, t);
  return c[0] && c[1] && c[2] && c[3];
}

}  // namespace zimp::controller
