#pragma once
// Single-sided FFT magnitude spectrum of a uniformly sampled signal (FFTW), with a gait's
// fundamental and harmonics located on it.

#include <vector>

namespace zimp {

struct Spectrum {
  std::vector<double> frequency_hz;
  std::vector<double> magnitude;  // amplitude of a sinusoid at that bin (Hann-window corrected)
};

// The mean is removed and a Hann window applied before the transform.
Spectrum magnitude_spectrum(const std::vector<double>& samples, double sample_rate_hz);

struct HarmonicMark {
  int order = 0;            // 1 = fundamental
  double frequency_hz = 0.0;
  double magnitude = 0.0;   // the largest spectrum value within the tolerance
};
// Marks k * fundamental for k = 1..count, each with the spectrum's peak within +-tolerance_hz.
std::vector<HarmonicMark> mark_harmonics(const Spectrum& spectrum, double fundamental_hz, int count, double tolerance_hz);

}  // namespace zimp
