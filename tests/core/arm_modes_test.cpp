#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "test_configs.hpp"
#include "zimp/core/arm_analysis.hpp"
#include "zimp/core/arm_model.hpp"

namespace zimp {
namespace {

ArmAnalysis stock(double payload, ArmRegime regime) { return analyze_arm(test::stock_robot(), test::stock_arm(), payload, regime); }

TEST(ArmModes, FrequenciesMatchTheStateSpaceEigenvalues) {
  // Undamped: the eigenvalues of [0 I; -M^-1 K, 0] are +-j w_i, an independent route to w_i.
  ArmSetup setup = make_arm_setup(test::stock_arm(), 2.5, ArmRegime::CD);
  setup.springs.damping.setZero();
  const ArmLinearization lin = linearize_arm(test::stock_arm(), 2.5, setup.springs, setup.q_nominal);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a.topRightCorner<3, 3>().setIdentity();
  a.bottomLeftCorner<3, 3>() = -lin.mass.inverse() * lin.stiffness;
  const Eigen::VectorXcd ev = a.eigenvalues();
  std::vector<double> w;
  for (int i = 0; i < 6; ++i) {
    if (ev[i].imag() > 0) w.push_back(ev[i].imag() / (2 * M_PI));
  }
  std::sort(w.begin(), w.end());
  const std::vector<ArmMode> modes = arm_modes(lin);
  ASSERT_EQ(w.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(modes[static_cast<std::size_t>(i)].frequency_hz, w[static_cast<std::size_t>(i)], 1e-9);
}

TEST(ArmModes, EquivalentImpedanceReproducesTheModalFrequency) {
  const ArmAnalysis a = stock(2.5, ArmRegime::CD);
  const ArmMode& m = a.modes[static_cast<std::size_t>(a.dominant_mode)];
  EXPECT_EQ(m.direction, ModeDirection::Longitudinal);
  EXPECT_NEAR(std::sqrt(a.equivalent.stiffness / a.equivalent.mass) / (2 * M_PI), m.frequency_hz, 1e-9);
  EXPECT_NEAR(a.equivalent.damping / (2 * std::sqrt(a.equivalent.stiffness * a.equivalent.mass)), m.damping_ratio, 1e-9);
}

TEST(ArmModes, DampingForRatioHitsTheTarget) {
  const ArmAnalysis a = stock(2.5, ArmRegime::CD);
  const double c = damping_for_ratio(test::stock_arm(), 2.5, a.setup.springs, a.setup.q_nominal, kSagittalAxis, 1.0);
  ArmSetup s = a.setup;
  s.springs.damping = Vec3::Constant(c);
  const ArmAnalysis b = analyze_arm(test::stock_robot(), test::stock_arm(), s);
  EXPECT_NEAR(b.modes[static_cast<std::size_t>(b.dominant_mode)].damping_ratio, 1.0, 1e-9);
}

TEST(ArmModes, RegimeBands) {
  EXPECT_EQ(classify_regime(0.1), ArmRegime::UD);
  EXPECT_EQ(classify_regime(1.0), ArmRegime::CD);
  EXPECT_EQ(classify_regime(3.0), ArmRegime::OD);
}

TEST(ArmModes, WeakSpringsUnderAHeavyLoadCollapse) {
  ArmParams arm = test::stock_arm();
  arm.spring_sets[0].stiffness = Vec3(5, 2, 0.5);
  EXPECT_THROW(analyze_arm(test::stock_robot(), arm, 3.0, ArmRegime::CD), std::domain_error);
}

TEST(ArmModes, NoSpringSetForThePayloadIsAnError) {
  EXPECT_THROW(make_arm_setup(test::stock_arm(), 50.0, ArmRegime::CD), std::invalid_argument);
}

// The paper's Fig. 5b with the stock arm: for 2.5 kg UD has one peak between 0.8 and 1.3 Hz,
// CD and OD none. And every stock set-up classifies as the regime it is named for.
TEST(ArmModes, StockArmReproducesFig5b) {
  const auto f = log_space(0.1, 100.0, 400);
  const BodeResponse ud = bode(stock(2.5, ArmRegime::UD).reduced, f);
  ASSERT_TRUE(ud.peak_hz.has_value());
  EXPECT_GT(*ud.peak_hz, 0.8);
  EXPECT_LT(*ud.peak_hz, 1.3);
  EXPECT_FALSE(bode(stock(2.5, ArmRegime::CD).reduced, f).peak_hz.has_value());
  EXPECT_FALSE(bode(stock(2.5, ArmRegime::OD).reduced, f).peak_hz.has_value());
}

TEST(ArmModes, StockSetupsClassifyAsNamed) {
  for (double payload : {2.0, 2.5, 5.0, 8.0}) {
    for (ArmRegime r : {ArmRegime::UD, ArmRegime::CD, ArmRegime::OD}) {
      EXPECT_EQ(stock(payload, r).regime, r) << payload << " kg " << to_string(r);
    }
  }
}

}  // namespace
}  // namespace zimp
