#include "zimp/core/gaussian_noise.hpp"

#include <cmath>

namespace zimp {
namespace {

// Uniform on [-1, 1) from the engine's top 53 bits: exact, no rounding in the conversion.
double uniform_symmetric(std::mt19937_64& engine) {
  constexpr double kTwoToMinus52 = 1.0 / 4503599627370496.0;  // 2^-52
  return static_cast<double>(engine() >> 11) * kTwoToMinus52 - 1.0;
}

}  // namespace

GaussianNoise make_gaussian_noise(std::uint64_t seed) {
  GaussianNoise n;
  n.engine.seed(seed);
  return n;
}

double gaussian_sample(GaussianNoise& noise, double sigma) {
  if (!(sigma > 0.0)) return 0.0;
  if (noise.has_spare) {
    noise.has_spare = false;
    return sigma * noise.spare;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {  // a point in the unit disc, the origin excluded (accepted with probability pi/4)
    u = uniform_symmetric(noise.engine);
    v = uniform_symmetric(noise.engine);
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  noise.spare = v * scale;
  noise.has_spare = true;
  return sigma * u * scale;
}

}  // namespace zimp
