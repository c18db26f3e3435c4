// The simulator's noise source (core/gaussian_noise.hpp): its stream is pinned (a change to the
// engine, the uniform or the transform changes every seeded log and must be seen here), and it
// is a standard Gaussian.
#include "zimp/core/gaussian_noise.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

namespace zimp {
namespace {

TEST(GaussianNoise, TheStreamOfASeedIsPinnedBitForBit) {
  GaussianNoise n = make_gaussian_noise(42);
  // Printed by this implementation once (with %a, at -O0 and -O3 alike): any other stream fails.
  const std::vector<double> expected = {0x1.4b37d0b4daa8fp+0,  0x1.68f438d8aec29p-1, 0x1.978762f4a05dcp-2,
                                        -0x1.25efc127557c4p-1, 0x1.1e599fb914974p+0, -0x1.e81c87dfcf307p+0};
  for (double e : expected) {
    const double got = gaussian_sample(n, 1.0);
    EXPECT_EQ(got, e) << std::hexfloat << got << " against " << e;
  }
}

TEST(GaussianNoise, SamplesAreAStandardGaussianScaledBySigma) {
  GaussianNoise n = make_gaussian_noise(7);
  constexpr int kSamples = 200000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  int within_one = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = gaussian_sample(n, 2.0) / 2.0;
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    within_one += std::abs(x) < 1.0 ? 1 : 0;
  }
  const double mean = sum / kSamples, var = sum_sq / kSamples - mean * mean;
  // Standard errors at 200k samples: mean 0.0022, variance 0.0032, kurtosis 0.011, P(|x|<1) 0.001.
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.015);
  EXPECT_NEAR(sum_4 / kSamples, 3.0, 0.05);
  EXPECT_NEAR(static_cast<double>(within_one) / kSamples, 0.682689, 0.005);
}

TEST(GaussianNoise, NoNoiseDrawsNothing) {
  GaussianNoise a = make_gaussian_noise(3), b = make_gaussian_noise(3);
  EXPECT_EQ(gaussian_sample(a, 0.0), 0.0);
  EXPECT_EQ(gaussian_sample(a, -1.0), 0.0);
  EXPECT_EQ(gaussian_sample(a, std::nan("")), 0.0);
  EXPECT_EQ(gaussian_sample(a, 0.5), gaussian_sample(b, 0.5));
}

TEST(GaussianNoise, TheSameSeedGivesTheSameStreamAndAnotherSeedAnother) {
  GaussianNoise a = make_gaussian_noise(11), b = make_gaussian_noise(11), c = make_gaussian_noise(12);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = gaussian_sample(a, 1.0);
    EXPECT_EQ(x, gaussian_sample(b, 1.0));
    differ += x != gaussian_sample(c, 1.0) ? 1 : 0;
  }
  EXPECT_EQ(differ, 100);
}

}  // namespace
}  // namespace zimp
