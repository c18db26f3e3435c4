#include "zimp/sim/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace zimp::sim {

const char* to_string(DisturbanceType t) {
  switch (t) {
    case DisturbanceType::ImpulseTrain: return "impulse_train";
    case DisturbanceType::Sinusoid: return "sinusoid";
    case DisturbanceType::Chirp: return "chirp";
    case DisturbanceType::PullRelease: return "pull_release";
  }
  return "?";
}

double Disturbance::end() const {
  switch (type) {
    case DisturbanceType::ImpulseTrain: return start + (count - 1) * period + pulse_width;
    case DisturbanceType::Sinusoid:
    case DisturbanceType::Chirp: return start + duration;
    case DisturbanceType::PullRelease: return start + ramp + hold;
  }
  return start;
}

Vec3 disturbance_force(const Disturbance& d, double t) {
  const double tau = t - d.start;
  if (tau < 0.0 || t >= d.end()) return Vec3::Zero();
  double magnitude = 0.0;
  switch (d.type) {
    case DisturbanceType::ImpulseTrain: {
      const double in_period = tau - std::floor(tau / d.period) * d.period;
      magnitude = in_period < d.pulse_width ? d.amplitude : 0.0;
      break;
    }
    case DisturbanceType::Sinusoid: magnitude = d.amplitude * std::sin(2.0 * M_PI * d.frequency * tau); break;
    case DisturbanceType::Chirp: {
      // Phase of f(t) = f0 (f1/f0)^(t/T): 2 pi f0 T (r^(t/T) - 1) / ln r.
      const double ln_r = std::log(d.f_end / d.f_start);
      const double phase = 2.0 * M_PI * d.f_start * d.duration * (std::exp(ln_r * tau / d.duration) - 1.0) / ln_r;
      magnitude = d.amplitude * std::sin(phase);
      break;
    }
    case DisturbanceType::PullRelease: magnitude = d.amplitude * std::min(tau / d.ramp, 1.0); break;
  }
  return magnitude * d.direction;
}

Vec3 disturbance_force(const std::vector<Disturbance>& list, double t) {
  Vec3 f = Vec3::Zero();
  for (const Disturbance& d : list) f += disturbance_force(d, t);
  return f;
}

std::vector<DisturbanceEdge> disturbance_edges(const std::vector<Disturbance>& list) {
  std::vector<DisturbanceEdge> edges;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Disturbance& d = list[i];
    std::ostringstream what;
    what << to_string(d.type) << " " << d.amplitude << " N along (" << d.direction.x() << ", " << d.direction.y() << ", "
         << d.direction.z() << ")";
    const int idx = static_cast<int>(i);
    if (d.type == DisturbanceType::ImpulseTrain) {
      for (int p = 0; p < d.count; ++p) {
        const std::string text = what.str() + " pulse " + std::to_string(p + 1) + "/" + std::to_string(d.count);
        const double t0 = d.start + p * d.period;
        edges.push_back({t0, true, idx, text, d.amplitude});
        edges.push_back({t0 + d.pulse_width, false, idx, text, d.amplitude});
      }
    } else {
      edges.push_back({d.start, true, idx, what.str(), d.amplitude});
      edges.push_back({d.end(), false, idx, what.str(), d.amplitude});
    }
  }
  std::stable_sort(edges.begin(), edges.end(), [](const DisturbanceEdge& a, const DisturbanceEdge& b) { return a.time < b.time; });
  return edges;
}

}  // namespace zimp::sim
