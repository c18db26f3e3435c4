// `zimp analyze solvers` on the log of a short walking session: every MPC problem rebuilt from
// the recorded inputs, both solvers agree, one JSON document; bad input exits 2.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace zimp {
namespace {

using test::run_command;

const std::string kZimp = ZIMP_BINARY;
const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

// A 3 s walk (start at 0.5 s) of the stock scenario: some 130 MPC solves.
std::string walking_log(const std::string& dir) {
  const std::string scenario = dir + "/walk.yaml";
  test::write_file(scenario, "scenario:\n  name: walk_short\n  robot: " + kConfigs + "/aliengo.yaml\n  arm: " + kConfigs +
                                 "/arm.yaml\n  payload: 2.0\n  regime: cd\n  controller: " + kConfigs +
                                 "/controller.yaml\n  gait: " + kConfigs +
                                 "/gait_back_diagonal_crawl_df08.yaml\n  forward_speed: 0.1\n  walk_start: 0.5\n"
                                 "  duration: 3.0\n  timing: lockstep\n");
  const auto r = run_command(kZimp + " session --scenario " + scenario + " --out " + dir + "/s --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out)["log"].get<std::string>();
}

TEST(CliAnalyzeSolvers, EveryProblemOfASessionAgreesWithIpopt) {
  const std::string dir = test::scratch_dir("analyze_solvers");
  const std::string log = walking_log(dir);
  const auto r = run_command(kZimp + " analyze solvers --log " + log + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // One problem per recorded ZIMP_PLAN: the controller rebuilt what it solved in the session.
  const auto info = run_command(kZimp + " log info " + log + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const int plans = nlohmann::json::parse(info.out)["channels"]["ZIMP_PLAN"]["count"].get<int>();
  EXPECT_GT(plans, 100);
  EXPECT_EQ(j["problems"].get<int>(), plans);
  EXPECT_EQ(j["horizon"].get<int>(), 20);
  EXPECT_EQ(j["nx"].get<int>(), 12);
  EXPECT_TRUE(j["agree"].get<bool>());
  EXPECT_LT(j["max_rel_cost_diff"].get<double>(), 1e-5);
  EXPECT_LT(j["max_input_diff_n"].get<double>(), 1e-3);
  EXPECT_LT(j["max_violation"].get<double>(), 1e-6);
  EXPECT_EQ(j["structured"]["failures"].get<int>(), 0);
  EXPECT_GT(j["structured"]["mean_iterations"].get<double>(), 0.0);
  EXPECT_GT(j["ipopt"]["median_ms"].get<double>(), j["structured"]["median_ms"].get<double>());
  // The solve times the session's controller recorded in its plans, one per plan, beside the passes'.
  EXPECT_EQ(j["recorded"]["plans"].get<int>(), plans);
  EXPECT_EQ(j["recorded"]["solver"].get<std::string>(), "structured");
  EXPECT_GT(j["recorded"]["median_ms"].get<double>(), 0.0);
  EXPECT_GE(j["recorded"]["p99_ms"].get<double>(), j["recorded"]["median_ms"].get<double>());
}

TEST(CliAnalyzeSolvers, BadInputExitsTwoWithOneLine) {
  const std::string dir = test::scratch_dir("analyze_solvers_bad");
  auto r = run_command(kZimp + " analyze solvers --log " + dir + "/missing.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.lcmlog"), std::string::npos) << r.err;
  // A log with nothing the controller answered: says so, names the log.
  test::write_file(dir + "/empty.lcmlog", "");
  r = run_command(kZimp + " analyze solvers --log " + dir + "/empty.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("empty.lcmlog"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace zimp
