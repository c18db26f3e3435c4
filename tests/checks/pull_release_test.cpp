// The walking pull-release (checks/README.md "Pull-release while walking"): on
// datasets/campaigns/pull_release.yaml itself, reduced to its first seed and to the stock nominal
// and the ARMPC on the observer, through `zimp campaign`: the nominal falls during the pull, the
// ARMPC walks it out with its margin above 0.04 m nearly all the time.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "reduced_campaign.hpp"

namespace zimp::test {
namespace {

TEST(PullRelease, NominalFallsAndTheArmpcOnTheObserverWalksOn) {
  const CommandResult r = run_reduced_campaign(
      "pull_release",
      {{"values: [../configs/controller.yaml, ../configs/controller_observer.yaml, ../configs/controller_armpc.yaml, "
        "../configs/controller_armpc_observer.yaml],\n       labels: [nominal, nominal_observer, armpc, armpc_observer]",
        "values: [../configs/controller.yaml, ../configs/controller_armpc_observer.yaml], labels: [nominal, armpc_observer]"},
       {"{name: seed, key: scenario.noise.seed, values: [1, 2, 3]}", "{name: seed, key: scenario.noise.seed, values: [1]}"}});
  // A fallen session fails its checks: the campaign says so with exit 1, and still aggregates.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::map<std::string, nlohmann::json> row;
  for (const auto& x : j.at("rows")) row[x.at("controller").get<std::string>()] = x;
  ASSERT_EQ(row.size(), 2u) << r.out;
  EXPECT_EQ(row.at("nominal").at("fell").get<int>(), 1);
  EXPECT_EQ(row.at("armpc_observer").at("fell").get<int>(), 0);
  // README (checks/README.md "Pull-release while walking"): 0.00 % of ticks under 0.04 m, mean margin
  // 0.080 m, peak effort 71 N.
  EXPECT_LT(row.at("armpc_observer").at("violation_percent").get<double>(), 0.5);
  EXPECT_NEAR(row.at("armpc_observer").at("mean_margin_m").get<double>(), 0.080, 0.002);
  EXPECT_NEAR(row.at("armpc_observer").at("peak_grf_effort_n").get<double>(), 71.5, 1.0);
}

}  // namespace
}  // namespace zimp::test
