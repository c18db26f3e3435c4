#pragma once
// Gaussian noise whose every sample is fixed by this file, so that a seeded simulation gives the
// same log on every machine and standard library: std::normal_distribution's algorithm is the
// implementation's own (libstdc++ and libc++ give different streams from one engine). The engine
// is std::mt19937_64, whose sequence the C++ standard specifies; the uniform is the engine's top
// 53 bits; the transform is Marsaglia's polar method. Its one libm call is std::log (std::sqrt is
// exact in IEEE arithmetic), so two machines agree bit for bit when their libm's log does (the
// same glibc does).

#include <cstdint>
#include <random>

namespace zimp {

struct GaussianNoise {
  std::mt19937_64 engine;
  double spare = 0.0;      // the polar method makes two samples at a time: the second, kept
  bool has_spare = false;
};

GaussianNoise make_gaussian_noise(std::uint64_t seed);

// One sample of N(0, sigma^2); 0 without drawing when sigma is not positive (noise switched off
// leaves the stream where it was).
double gaussian_sample(GaussianNoise& noise, double sigma);

}  // namespace zimp
