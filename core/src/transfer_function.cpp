#include "zimp/core/transfer_function.hpp"

#include <cmath>
#include <stdexcept>

#include "zimp/core/types.hpp"

namespace zimp {

std::complex<double> zmp_transfer_function(const ReducedArmModel& m, std::complex<double> s) {
  const auto num = m.load_height * m.damping * s + m.load_height * m.stiffness + kGravity * m.load_mass;
  const auto den = (m.load_mass * s * s + m.damping * s + m.stiffness) * (m.total_mass * kGravity);
  return num / den;
}

std::vector<double> log_space(double f_min, double f_max, int points) {
  if (!(f_min > 0 && f_max > f_min && points >= 2)) throw std::invalid_argument("log_space: need 0 < f_min < f_max, points >= 2");
  std::vector<double> f(static_cast<std::size_t>(points));
  const double step = std::log10(f_max / f_min) / (points - 1);
  for (int i = 0; i < points; ++i) f[static_cast<std::size_t>(i)] = f_min * std::pow(10.0, step * i);
  return f;
}

BodeResponse bode(const ReducedArmModel& model, const std::vector<double>& frequency_hz) {
  BodeResponse r;
  r.frequency_hz = frequency_hz;
  for (double f : frequency_hz) {
    const auto g = zmp_transfer_function(model, {0.0, 2.0 * M_PI * f});
    r.magnitude.push_back(std::abs(g));
    r.phase_deg.push_back(std::arg(g) * 180.0 / M_PI);
  }
  const auto db = [](double mag) { return 20.0 * std::log10(mag); };
  double best = 0.0;
  for (std::size_t i = 1; i + 1 < r.magnitude.size(); ++i) {
    const bool local_max = r.magnitude[i] >= r.magnitude[i - 1] && r.magnitude[i] > r.magnitude[i + 1];
    const double rise = db(r.magnitude[i]) - db(r.magnitude.front());
    if (local_max && rise > kResonantPeakMinDb && rise > best) {
      best = rise;
      r.peak_hz = r.frequency_hz[i];
      r.peak_gain_db = rise;
    }
  }
  return r;
}

}  // namespace zimp
