#pragma once
// The scenario's end-effector reference (`ee_reference:`): a path the controller is asked to hold
// the end-effector on, relative to where the end-effector is when it starts (its anchor), sent on
// ZIMP_TELEOP every tick from `start` (sim/README.md "Scenario files").
//
//   {type: sine, axis: y, amplitude: A, frequency: F, start: S}        A sin(2 pi F t) along the axis
//   {type: circle, plane: yz, radius: R, frequency: F, start: S}       about the anchor, radius ramped in over 1/F
//   {type: targets, points: [dx, dy, dz, ...], hold_s: H, start: S}    each offset held H s, in order

#include <array>
#include <vector>

#include "zimp/core/config.hpp"
#include "zimp/core/types.hpp"

namespace zimp::sim {

enum class EeReferenceType { Sine, Circle, Targets };

struct EeReferenceSpec {
  EeReferenceType type = EeReferenceType::Sine;
  double start_s = 0.0;
  double frequency_hz = 0.0;      // sine, circle
  int axis = 1;                   // sine: 0 x, 1 y, 2 z (world)
  double amplitude = 0.0;         // sine, m
  std::array<int, 2> plane{1, 2}; // circle: its two world axes, the first leading
  double radius = 0.0;            // circle, m
  std::vector<Vec3> points;       // targets: offsets from the anchor, m
  double hold_s = 0.0;            // targets
};

// Reads the `ee_reference` mapping; ConfigError naming the field for a bad one.
EeReferenceSpec parse_ee_reference(const ConfigReader& r);

// The reference at `t` s of sim time (t >= start): its offset from the anchor and its rate.
struct EeReferencePoint {
  Vec3 offset = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};
EeReferencePoint ee_reference_at(const EeReferenceSpec& spec, double t);

}  // namespace zimp::sim
