#include <gtest/gtest.h>

#include "zimp/core/transfer_function.hpp"
#include "zimp/core/types.hpp"

namespace zimp {
namespace {

ReducedArmModel model(double zeta) {
  ReducedArmModel m{2.5, 140.0, 0.0, 0.35, 29.0};
  m.damping = 2.0 * zeta * std::sqrt(m.stiffness * m.load_mass);
  return m;
}

TEST(TransferFunction, StaticGainIsHandDerived) {
  const ReducedArmModel m = model(0.3);
  const double g0 = (0.35 * 140.0 + 9.81 * 2.5) / (140.0 * 29.0 * 9.81);
  EXPECT_NEAR(std::abs(zmp_transfer_function(m, 0.0)), g0, 1e-15);
}

TEST(TransferFunction, HighFrequencyAsymptote) {
  const ReducedArmModel m = model(1.0);
  const double w = 2 * M_PI * 1e4;  // |G| -> z c / (m m_tot g w)
  EXPECT_NEAR(std::abs(zmp_transfer_function(m, {0.0, w})) * w, 0.35 * m.damping / (2.5 * 29.0 * 9.81), 1e-6);
}

TEST(TransferFunction, UnderdampedPeaksNearNaturalFrequency) {
  const BodeResponse b = bode(model(0.05), log_space(0.1, 100.0, 2000));
  ASSERT_TRUE(b.peak_hz.has_value());
  EXPECT_NEAR(*b.peak_hz, std::sqrt(140.0 / 2.5) / (2 * M_PI), 0.02);
  EXPECT_GT(b.peak_gain_db, 15.0);
}

TEST(TransferFunction, CriticallyDampedAndOverdampedHaveNoPeak) {
  EXPECT_FALSE(bode(model(1.0), log_space(0.1, 100.0, 400)).peak_hz.has_value());
  EXPECT_FALSE(bode(model(3.0), log_space(0.1, 100.0, 400)).peak_hz.has_value());
}

TEST(TransferFunction, LogSpaceEndpoints) {
  const auto f = log_space(0.1, 100.0, 4);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_NEAR(f[0], 0.1, 1e-15);
  EXPECT_NEAR(f[1], 1.0, 1e-12);
  EXPECT_NEAR(f[3], 100.0, 1e-10);
  EXPECT_THROW(log_space(0.0, 1.0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace zimp
