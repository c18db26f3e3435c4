// Campaign grids, the parallel resumable runner and the aggregates, with a fake session command.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"
#include "campaign_fixture.hpp"
#include "zimp/checks/campaign_file.hpp"
#include "zimp/core/config.hpp"

namespace zimp {
namespace {

namespace fs = std::filesystem;
using test::row;
using test::run_command;
using test::write_campaign;
const std::string kZimp = ZIMP_BINARY;
const std::string kFake = FAKE_SESSION;

TEST(CampaignFile, ExpandsTheGridInOrderWithOverridesAndAbsolutePaths) {
  const std::string dir = test::scratch_dir("campaign_expand");
  const auto c = checks::load_campaign(write_campaign(dir));
  EXPECT_EQ(c.group_by, (std::vector<std::string>{"regime", "payload"}));  // seed left out by default
  const auto runs = checks::expand_campaign(c);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].id, "regime-ud_payload-2_seed-1");
  EXPECT_EQ(runs[1].id, "regime-ud_payload-2_seed-2");
  EXPECT_EQ(runs[7].id, "regime-cd_payload-5_seed-2");
  const ConfigReader s = ConfigReader(runs[7].scenario_yaml, "run").child("scenario");
  EXPECT_EQ(s.text("regime"), "cd");
  EXPECT_DOUBLE_EQ(s.number("payload"), 5.0);
  EXPECT_DOUBLE_EQ(s.number("duration"), 1.5);
  EXPECT_DOUBLE_EQ(s.child("noise").number("seed"), 2.0);
  EXPECT_EQ(s.text("robot"), fs::weakly_canonical(dir + "/robot.yaml").string());
}

// A task set: an axis over whole scenario files (key base_scenario), each run starting from its
// own, the other axes and set: applied to every one (datasets/campaigns/lab.yaml).
TEST(CampaignFile, BaseScenarioAxisStartsEachRunFromItsOwnScenario) {
  const std::string dir = test::scratch_dir("campaign_base_axis");
  test::write_file(dir + "/robot.yaml", "robot: {}\n");
  test::write_file(dir + "/walk.yaml", "scenario:\n  name: walk\n  robot: robot.yaml\n  controller: a.yaml\n  forward_speed: 0.1\n  duration: 5\n");
  test::write_file(dir + "/stand.yaml", "scenario:\n  name: stand\n  robot: robot.yaml\n  controller: a.yaml\n  duration: 9\n");
  test::write_file(dir + "/a.yaml", "a\n");
  test::write_file(dir + "/b.yaml", "b\n");
  const std::string campaign = "campaign:\n  name: tasks\n  set: {scenario.duration: 2}\n  axes:\n"
                               "    - {name: task, key: base_scenario, values: [walk.yaml, stand.yaml]}\n"
                               "    - {name: controller, key: scenario.controller, values: [a.yaml, b.yaml]}\n";
  test::write_file(dir + "/tasks.yaml", campaign);
  const auto runs = checks::expand_campaign(checks::load_campaign(dir + "/tasks.yaml"));
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].id, "task-walk_controller-a");
  EXPECT_EQ(runs[3].id, "task-stand_controller-b");
  const ConfigReader walk = ConfigReader(runs[1].scenario_yaml, "run").child("scenario");
  EXPECT_EQ(walk.text("name"), "walk");
  EXPECT_DOUBLE_EQ(walk.number("forward_speed"), 0.1);
  EXPECT_DOUBLE_EQ(walk.number("duration"), 2.0);
  EXPECT_EQ(walk.text("controller"), fs::weakly_canonical(dir + "/b.yaml").string());
  const ConfigReader stand = ConfigReader(runs[2].scenario_yaml, "run").child("scenario");
  EXPECT_EQ(stand.text("name"), "stand");
  EXPECT_FALSE(stand.has("forward_speed"));
  EXPECT_EQ(stand.text("robot"), fs::weakly_canonical(dir + "/robot.yaml").string());
  // A key one of the bases lacks is an error naming that base; so is base_scenario beside the axis.
  test::write_file(dir + "/bad.yaml", "campaign:\n  name: tasks\n  axes:\n"
                                      "    - {name: task, key: base_scenario, values: [walk.yaml, stand.yaml]}\n"
                                      "    - {name: v, key: scenario.forward_speed, values: [0.1, 0.2]}\n");
  try {
    checks::load_campaign(dir + "/bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stand.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("campaign.axes[1].key"), std::string::npos) << e.what();
  }
  test::write_file(dir + "/both.yaml", "campaign:\n  name: tasks\n  base_scenario: walk.yaml\n  axes:\n"
                                       "    - {name: task, key: base_scenario, values: [walk.yaml, stand.yaml]}\n");
  try {
    checks::load_campaign(dir + "/both.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.base_scenario"), std::string::npos) << e.what();
  }
}

TEST(CampaignFile, ErrorsNameTheField) {
  const std::string dir = test::scratch_dir("campaign_errors");
  try {
    checks::load_campaign(write_campaign(dir, "  group_by: [regime, terrain]\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.group_by[1]"), std::string::npos) << e.what();
  }
  test::write_file(dir + "/bad.yaml", "campaign:\n  name: x\n  base_scenario: nowhere.yaml\n  axes: []\n");
  const auto r = run_command(kZimp + " campaign " + dir + "/bad.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("campaign.base_scenario"), std::string::npos) << r.err;
}

TEST(CampaignFile, ViolinMarginAxisIsCheckedAndTicksOffItAreCounted) {
  const std::string dir = test::scratch_dir("campaign_violin_axis");
  const std::string file = write_campaign(dir);
  std::string text = test::slurp(file);
  const std::string panels = "panels: [payload]}";
  test::write_file(dir + "/bad.yaml", std::string(text).replace(text.find(panels), panels.size(), "panels: [payload], y_range: [0.1, -0.1]}"));
  try {
    checks::load_campaign(dir + "/bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.violin.y_range"), std::string::npos) << e.what();
  }
  // The fake UD 5 kg sessions reach -0.01 m: below an axis from 0, so counted on the panel.
  test::write_file(file, text.replace(text.find(panels), panels.size(), "panels: [payload], y_range: [0.0, 0.2]}"));
  const auto r = run_command(kZimp + " campaign " + file + " --jobs 2 --out " + dir + "/out --session-command '" + kFake +
                             " --scenario {scenario} --out {out}'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string gp = test::slurp(dir + "/out/violin.gp");
  EXPECT_NE(gp.find("set yrange [0:0.2]"), std::string::npos) << gp;
  EXPECT_NE(gp.find(" off axis' at 1,"), std::string::npos) << gp;  // UD is the first violin
  EXPECT_EQ(gp.find(" off axis' at 2,"), std::string::npos) << gp;  // CD never leaves the axis
}

TEST(Campaign, RunsInParallelAggregatesAndResumes) {
  const std::string dir = test::scratch_dir("campaign_run");
  const std::string file = write_campaign(dir);
  const std::string counter = dir + "/count.txt";
  const std::string cmd = "FAKE_SESSION_COUNTER=" + counter + " " + kZimp + " campaign " + file + " --jobs 2 --out " + dir +
                          "/out --json --session-command '" + kFake + " --scenario {scenario} --out {out}'";
  auto r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto agg = nlohmann::json::parse(r.out);
  EXPECT_EQ(agg["sessions"], 8);
  ASSERT_EQ(agg["rows"].size(), 4u);
  // CD holds 0.10 - 0.01 p: no violations, minimum exactly that.
  EXPECT_DOUBLE_EQ(row(agg, "cd", "2")["violation_percent"].get<double>(), 0.0);
  EXPECT_NEAR(row(agg, "cd", "5")["min_margin_m"].get<double>(), 0.05, 1e-9);
  // UD swings 0.06 about it: min 0.02 (2 kg), -0.01 (5 kg); violations where sin < (0.04 - m0) / A.
  EXPECT_NEAR(row(agg, "ud", "2")["min_margin_m"].get<double>(), 0.02, 1e-9);
  EXPECT_NEAR(row(agg, "ud", "5")["min_margin_m"].get<double>(), -0.01, 1e-9);
  EXPECT_GT(row(agg, "ud", "5")["violation_percent"].get<double>(), row(agg, "ud", "2")["violation_percent"].get<double>());
  EXPECT_EQ(row(agg, "ud", "5")["sessions"], 2);
  EXPECT_NEAR(row(agg, "ud", "2")["margin_iqr_m"].get<double>(), 2 * 0.06 * std::sin(M_PI / 4), 0.01);
  for (const char* f : {"aggregate.md", "aggregate.csv", "aggregate.json", "violin.png"}) EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_TRUE(fs::exists(dir + "/out/runs/regime-ud_payload-5_seed-2/verdict.json"));
  EXPECT_TRUE(fs::exists(dir + "/out/runs/regime-ud_payload-5_seed-2/session.lcmlog"));
  const std::string first_calls = test::slurp(counter);
  EXPECT_EQ(std::count(first_calls.begin(), first_calls.end(), '\n'), 8);

  // Again: nothing runs, the same aggregate. Then one run's verdict is lost: only it runs.
  r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["rows"], agg["rows"]);
  fs::remove(dir + "/out/runs/regime-cd_payload-2_seed-1/verdict.json");
  r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["rows"], agg["rows"]);
  const std::string calls = test::slurp(counter);
  EXPECT_EQ(std::count(calls.begin(), calls.end(), '\n'), 9);
  EXPECT_NE(r.err.find("8/8 sessions"), std::string::npos) << r.err;  // the progress line

  // --recheck checks the kept logs again without running a session; a tampered verdict is redone.
  test::write_file(dir + "/out/runs/regime-ud_payload-2_seed-1/verdict.json", R"({"pass": true, "metrics": {}})");
  r = run_command(cmd + " --recheck");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["rows"], agg["rows"]);
  EXPECT_EQ(test::slurp(counter), calls);
}

// kill -9 of the campaign in the middle of its third session: that session runs on as an orphan.
// The resumed campaign keeps the two finished runs, waits for the orphan (it must not clear a
// folder the orphan still writes into), runs the rest, and aggregates what an uninterrupted
// campaign does.
TEST(Campaign, KilledWithSignalNineResumesToTheSameAggregate) {
  const std::string dir = test::scratch_dir("campaign_kill9");
  const std::string file = write_campaign(dir);
  const std::string counter = dir + "/count.txt";
  const std::string campaign = kZimp + " campaign " + file + " --jobs 1 --out " + dir + "/out --json --session-command '" + kFake +
                               " --scenario {scenario} --out {out}'";
  const std::string env = "FAKE_SESSION_COUNTER=" + counter + " FAKE_SESSION_SLEEP=0.6 ";
  auto r = run_command("(" + env + campaign + " & pid=$!; while [ \"$(cat " + counter +
                       " 2>/dev/null | wc -l)\" -lt 3 ]; do sleep 0.02; done; kill -9 $pid; wait $pid)");
  EXPECT_EQ(r.exit_code, 137);
  EXPECT_FALSE(fs::exists(dir + "/out/aggregate.json"));
  r = run_command(env + campaign);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("regime-ud_payload-5_seed-1: waiting for its earlier session"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("8/8 sessions, 0 failed, 2 reused"), std::string::npos) << r.err;
  const std::string calls = test::slurp(counter);
  EXPECT_EQ(std::count(calls.begin(), calls.end(), '\n'), 3 + 6);  // the orphaned run again, and five more
  const auto resumed = nlohmann::json::parse(r.out);
  r = run_command(kZimp + " campaign " + file + " --jobs 2 --out " + dir + "/whole --json --session-command '" + kFake +
                  " --scenario {scenario} --out {out}'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(resumed["rows"], nlohmann::json::parse(r.out)["rows"]);
}

TEST(Catalog, IndexesAFolderOfLogsIncrementallyAndAnswersQueries) {
  const std::string dir = test::scratch_dir("catalog");
  const std::string session = " --session-command '" + kFake + " --scenario {scenario} --out {out}'";
  ASSERT_EQ(run_command(kZimp + " campaign " + write_campaign(dir) + " --out " + dir + "/logs" + session).exit_code, 0);
  // A log with no verdict beside it is checked by the catalog itself.
  fs::create_directories(dir + "/logs/loose");
  const std::string loose = dir + "/logs/runs/regime-ud_payload-5_seed-1/scenario.yaml";
  ASSERT_EQ(run_command(kFake + " --scenario " + loose + " --out " + dir + "/logs/loose").exit_code, 0);

  auto r = run_command(kZimp + " catalog " + dir + "/logs --json --query "
                       "\"SELECT regime, payload_kg, COUNT(*) AS n, SUM(pass) AS passed FROM sessions GROUP BY regime, payload_kg ORDER BY regime, payload_kg\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["logs"], 9);
  EXPECT_EQ(j["indexed"], 9);
  ASSERT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][0]["regime"], "cd");
  EXPECT_EQ(j["rows"][0]["n"], 2);
  EXPECT_EQ(j["rows"][0]["passed"], 2);
  EXPECT_EQ(j["rows"][3]["regime"], "ud");
  EXPECT_DOUBLE_EQ(j["rows"][3]["payload_kg"].get<double>(), 5.0);
  EXPECT_EQ(j["rows"][3]["n"], 3);  // with the loose log, whose own ZIMP_SESSION names its scenario
  // The loose log has no verdict beside it: the catalog checked it.
  r = run_command(kZimp + " catalog " + dir + "/logs --json --query \"SELECT pass, violation_percent FROM sessions WHERE path LIKE 'loose/%'\"");
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_EQ(j["rows"][0]["pass"], 0);
  EXPECT_DOUBLE_EQ(j["rows"][0]["violation_percent"].get<double>(), 42.5);
  // Second time: nothing re-read.
  r = run_command(kZimp + " catalog " + dir + "/logs --json --query \"SELECT COUNT(*) AS n FROM sessions WHERE error IS NULL\"");
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["logs"], 9);
  EXPECT_EQ(j["indexed"], 0);
  EXPECT_EQ(j["unchanged"], 9);
  EXPECT_EQ(j["rows"][0]["n"], 9);
  r = run_command(kZimp + " catalog " + dir + "/logs --query \"SELEC nonsense\"");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("catalog.sqlite: query"), std::string::npos) << r.err;
}

TEST(Campaign, AFailingSessionIsReportedAndTheRestAggregated) {
  const std::string dir = test::scratch_dir("campaign_fail");
  const auto r = run_command("FAKE_SESSION_FAIL_PAYLOAD=5 " + kZimp + " campaign " + write_campaign(dir) + " --jobs 2 --out " + dir +
                             "/out --json --session-command '" + kFake + " --scenario {scenario} --out {out}'");
  EXPECT_EQ(r.exit_code, 1);
  const auto agg = nlohmann::json::parse(r.out);
  EXPECT_EQ(agg["failures"].size(), 4u);
  EXPECT_NE(agg["failures"][0]["error"].get<std::string>().find("asked to fail"), std::string::npos);
  EXPECT_EQ(row(agg, "cd", "2")["checked"], 2);
  EXPECT_EQ(row(agg, "cd", "5")["checked"], 0);
  EXPECT_TRUE(fs::exists(dir + "/out/runs/regime-cd_payload-5_seed-1/failed.json"));
}

}  // namespace
}  // namespace zimp
