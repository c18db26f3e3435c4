#include <gtest/gtest.h>

#include <cmath>

#include "zimp/core/spectrum.hpp"

namespace zimp {
namespace {

TEST(Spectrum, RecoversSinusoidAmplitudesAtGaitHarmonics) {
  const double rate = 500.0;
  std::vector<double> x;
  for (int i = 0; i < 500 * 40; ++i) {
    const double t = i / rate;
    x.push_back(0.3 + 2.0 * std::sin(2 * M_PI * 0.5 * t) + 0.7 * std::sin(2 * M_PI * 1.0 * t + 0.4));
  }
  const Spectrum s = magnitude_spectrum(x, rate);
  EXPECT_NEAR(s.frequency_hz[1], 1.0 / 40.0, 1e-12);
  const auto marks = mark_harmonics(s, 0.5, 3, 0.03);
  ASSERT_EQ(marks.size(), 3u);
  EXPECT_NEAR(marks[0].magnitude, 2.0, 0.03);
  EXPECT_NEAR(marks[1].magnitude, 0.7, 0.02);
  EXPECT_LT(marks[2].magnitude, 0.01);
  EXPECT_LT(s.magnitude[0], 1e-3);  // mean removed (the 0.3 offset is gone)
}

TEST(Spectrum, RejectsTooShortSignals) { EXPECT_THROW(magnitude_spectrum({1.0, 2.0}, 100.0), std::invalid_argument); }

}  // namespace
}  // namespace zimp
