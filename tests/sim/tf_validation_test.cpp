// G(s) against the fixed-base simulator (paper Fig. 5a), in-process with a short sweep.
#include <gtest/gtest.h>

#include "sim_fixtures.hpp"
#include "zimp/sim/tf_validation.hpp"

namespace zimp::sim {
namespace {

TEST(TfValidation, StaticGainAgreesAndHighFrequenciesRollOff) {
  TfValidationOptions o;
  o.sweep_seconds = 12.0;
  o.points = 30;
  const TfValidation v = validate_transfer_function(test::stock_robot(), test::stock_arm(), o);
  ASSERT_EQ(v.sim_magnitude.size(), 30u);
  ASSERT_EQ(v.bands.size(), 10u);
  // Near 1 Hz both are the static answer: the force's moment about the ground plus the load's
  // spring deflection, f (z / (m g) + m_l / (k m_tot)).
  EXPECT_NEAR(v.bands.front().sim_gain_db, v.bands.front().model_gain_db, 1.5);
  // Both roll off: at 100 Hz well below the static gain.
  EXPECT_LT(v.sim_magnitude.back(), 0.2 * v.sim_magnitude.front());
  EXPECT_LT(v.model_magnitude.back(), 0.2 * v.model_magnitude.front());
  EXPECT_GT(v.match_percent, 0.0);
  EXPECT_LE(v.match_percent, 100.0);
}

TEST(TfValidation, FitAndAgreementDefinitions) {
  EXPECT_DOUBLE_EQ(fit_percent({1, 2, 3}, {1, 2, 3}), 100.0);
  EXPECT_DOUBLE_EQ(fit_percent({2, 2, 2}, {1, 2, 3}), 0.0);  // the mean is no fit
  EXPECT_DOUBLE_EQ(magnitude_agreement_percent(1.5, 1.0), 50.0);
  EXPECT_DOUBLE_EQ(magnitude_agreement_percent(3.0, 1.0), 0.0);
}

}  // namespace
}  // namespace zimp::sim
