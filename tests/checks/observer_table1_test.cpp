// The observer's RMS error against SIM_TRUTH in Table I's impulse and sinusoid scenarios, as
// controller/README.md "The observer" reports it: datasets/campaigns/table1.yaml itself, reduced
// to its first seed and the stock (static arm) controller, through `zimp campaign`, whose
// aggregate carries each cell's observer_rms_error_n (the verdict's figure).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "reduced_campaign.hpp"

namespace zimp::test {
namespace {

TEST(ObserverTable1, RmsErrorInTheImpulseAndSinusoidScenariosIsTheReadmesFigure) {
  const CommandResult r = run_reduced_campaign(
      "table1", {{"values: [../configs/controller.yaml, ../configs/controller_observer.yaml, ../configs/controller_armpc.yaml, "
                  "../configs/controller_armpc_observer.yaml],\n       labels: [nominal, nominal_observer, armpc, armpc_observer]",
                  "values: [../configs/controller.yaml], labels: [nominal]"},
                 {"{name: seed, key: scenario.noise.seed, values: [1, 2, 3]}", "{name: seed, key: scenario.noise.seed, values: [1]}"}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::map<std::string, double> error;
  for (const auto& row : j.at("rows")) {
    ASSERT_TRUE(row.at("observer_rms_error_n").is_number()) << row.dump();
    error[row.at("disturbance").get<std::string>()] = row.at("observer_rms_error_n").get<double>();
  }
  // README: 3.38 N (impulse), 2.48 N (sinusoid) and 1.22 N (flat), means of seeds 1-3 that differ by 0.015 N at most.
  EXPECT_NEAR(error.at("impulse"), 3.38, 0.03);
  EXPECT_NEAR(error.at("sinusoid"), 2.48, 0.03);
  EXPECT_NEAR(error.at("flat"), 1.22, 0.03);
}

}  // namespace
}  // namespace zimp::test
