#include "zimp/core/spectrum.hpp"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

namespace zimp {

Spectrum magnitude_spectrum(const std::vector<double>& samples, double sample_rate_hz) {
  const std::size_t n = samples.size();
  if (n < 4) throw std::invalid_argument("spectrum: need at least 4 samples");
  if (!(sample_rate_hz > 0)) throw std::invalid_argument("spectrum: sample rate must be positive");
  const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  std::vector<double> windowed(n);
  double window_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n - 1)));
    windowed[i] = (samples[i] - mean) * w;
    window_sum += w;
  }
  const std::size_t bins = n / 2 + 1;
  std::vector<std::complex<double>> out(bins);
  // FFTW_ESTIMATE: deterministic plans, no timing-dependent planner choices.
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), windowed.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                        FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  Spectrum s;
  s.frequency_hz.resize(bins);
  s.magnitude.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    s.frequency_hz[k] = static_cast<double>(k) * sample_rate_hz / static_cast<double>(n);
    const double one_sided = (k == 0 || (n % 2 == 0 && k == bins - 1)) ? 1.0 : 2.0;
    s.magnitude[k] = one_sided * std::abs(out[k]) / window_sum;
  }
  return s;
}

std::vector<HarmonicMark> mark_harmonics(const Spectrum& spectrum, double fundamental_hz, int count, double tolerance_hz) {
  std::vector<HarmonicMark> marks;
  for (int k = 1; k <= count; ++k) {
    HarmonicMark m{k, k * fundamental_hz, 0.0};
    for (std::size_t i = 0; i < spectrum.frequency_hz.size(); ++i) {
      if (std::abs(spectrum.frequency_hz[i] - m.frequency_hz) <= tolerance_hz) m.magnitude = std::max(m.magnitude, spectrum.magnitude[i]);
    }
    marks.push_back(m);
  }
  return marks;
}

}  // namespace zimp
