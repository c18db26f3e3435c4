#pragma once
// `zimp analyze fft`: spectra of the horizontal base acceleration in a log, with the gait's
// fundamental and harmonics marked (paper Fig. 5c-d).

#include <optional>
#include <string>

#include "zimp/core/spectrum.hpp"

namespace zimp::checks {

struct LogSpectrumOptions {
  std::string log_path;
  std::optional<double> step_frequency_hz;  // else the walking ZIMP_GAIT's
  std::optional<double> start_s;            // from the first state; else the first walking ZIMP_GAIT
  int harmonics = 4;
  double tolerance_hz = 0.1;
};

struct AxisSpectrum {
  Spectrum spectrum;
  std::vector<HarmonicMark> harmonics;
  double dominant_hz = 0.0;  // largest bin above 0.2 Hz
  double rms = 0.0;          // of the acceleration, m/s^2
};

struct LogSpectrum {
  std::string source;  // "sim_truth" (SIM_TRUTH base_acceleration) or "imu" (R f + g)
  std::string gait;
  double step_frequency_hz = 0.0;
  double sample_rate_hz = 0.0;
  double start_s = 0.0;
  std::size_t samples = 0;
  AxisSpectrum x, y;  // world x (sagittal when walking along x) and y (lateral)
};

// Throws InputError naming the file or what is missing (states, a step frequency).
LogSpectrum log_spectrum(const LogSpectrumOptions& options);

}  // namespace zimp::checks
