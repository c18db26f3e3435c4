#pragma once
// External forces at the arm's end-effector, as functions of sim time (pure: the same time gives
// the same force). Directions are world frame, unit length; world x by default.

#include <string>
#include <vector>

#include "zimp/core/types.hpp"

namespace zimp::sim {

enum class DisturbanceType { ImpulseTrain, Sinusoid, Chirp, PullRelease };
const char* to_string(DisturbanceType t);

struct Disturbance {
  DisturbanceType type = DisturbanceType::ImpulseTrain;
  Vec3 direction = Vec3::UnitX();
  double start = 0.0;      // s
  double amplitude = 0.0;  // N (peak; pull-release: the held force)
  // impulse_train: `count` pulses of `pulse_width` s, one every `period` s.
  int count = 8;
  double pulse_width = 0.2;
  double period = 2.0;
  // sinusoid: amplitude * sin(2 pi f (t - start)) for `duration` s.
  // chirp: exponential sweep from f_start to f_end over `duration` s (equal time per octave).
  double frequency = 1.0;
  double f_start = 1.0;
  double f_end = 100.0;
  double duration = 10.0;
  // pull_release: linear ramp over `ramp` s, held for `hold` s, then released at once.
  double ramp = 1.0;
  double hold = 3.0;

  double end() const;  // when it stops acting, s
};

// Force of one disturbance at time t (zero outside its interval).
Vec3 disturbance_force(const Disturbance& d, double t);
// Sum over the list.
Vec3 disturbance_force(const std::vector<Disturbance>& list, double t);

// Start and end marks of every disturbance (each pulse of a train is its own pair), in time order.
struct DisturbanceEdge {
  double time = 0.0;
  bool start = true;  // false: end
  int index = 0;      // into the list
  std::string text;   // "impulse_train pulse 3/8 30 N along (1, 0, 0)"
  double value = 0.0;  // N
};
std::vector<DisturbanceEdge> disturbance_edges(const std::vector<Disturbance>& list);

}  // namespace zimp::sim
