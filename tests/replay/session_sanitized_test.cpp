// `zimp session` with zimp, zimp-sim and zimp-controller as built: under the asan preset (label
// asan, scripts/test) the three run a short walking lockstep session with ASan + UBSan, and any
// report (which aborts the process) or leak (a non-zero exit) fails the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"

namespace zimp::test {
namespace {

const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

TEST(SessionSanitized, ShortWalkingLockstepSessionRunsClean) {
  const std::string dir = scratch_dir("session_sanitized");
  std::ofstream(dir + "/walk.yaml") << "scenario:\n  name: sanitized\n  robot: " << kConfigs << "/aliengo.yaml\n  arm: "
                                    << kConfigs << "/arm.yaml\n  controller: " << kConfigs << "/controller.yaml\n  gait: "
                                    << kConfigs << "/gait_back_diagonal_crawl_df08.yaml\n  payload: 2.0\n  regime: cd\n"
                                    << "  forward_speed: 0.1\n  walk_start: 0.5\n  duration: 3.0\n  timing: lockstep\n";
  // The sanitizers slow the nodes several times over: a generous stall timeout.
  const CommandResult r = run_command(std::string(ZIMP_BINARY) + " session --scenario " + dir + "/walk.yaml --out " + dir +
                                      "/out --execution processes --stall-timeout 30 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["fell"], false);
  EXPECT_DOUBLE_EQ(out["sim_time_s"].get<double>(), 3.0);
  const auto record = nlohmann::json::parse(slurp(dir + "/out/session.json"));
  ASSERT_EQ(record["processes"].size(), 2u);
  for (const auto& p : record["processes"]) {
    EXPECT_EQ(p["exit_code"], 0) << p["name"] << ": " << p["exit"] << "\n" << slurp(p["stderr"].get<std::string>());
  }
}

}  // namespace
}  // namespace zimp::test
