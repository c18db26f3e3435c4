// `zimp check` and `zimp analyze fft` as a user runs them, on hand-built LCM logs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"
#include "session_builder.hpp"

namespace zimp {
namespace {

using test::run_command;
const std::string kZimp = ZIMP_BINARY;

session_t session_with_scenario(const std::string& scenario_text) {
  session_t s{};
  s.utime = test::kStart_us - 1000;
  s.session_id = "test-session";
  s.source = session_t::SOURCE_SIM;
  s.robot = "aliengo";
  s.scenario = "crossing";
  s.configs = {config_file_t{"crossing.yaml", scenario_text, ""}};
  s.n_configs = 1;
  return s;
}

// 100 ticks, the CoM 1 mm a tick forward from 0.10 m behind the front edge (39 violations), a
// disturbance marker at tick 20.
std::string write_crossing_log(const std::string& dir,
                               const std::string& scenario_text = "name: crossing\nchecks: {window_start_s: 0}\n") {
  const std::string path = dir + "/crossing.lcmlog";
  const RobotParams robot = test::test_robot();
  const double front = test::standing_front_x(robot);
  test::LogWriter log(path);
  log.write(channel::kSession, session_with_scenario(scenario_text));
  for (int k = 0; k < 100; ++k) {
    const aliengo_state_t s = test::standing_state(robot, k);
    log.write(channel::kAliengoState, s);
    log.write(channel::kSimTruth, test::still_truth(s.utime, k, front - 0.10 + 0.001 * k));
    if (k == 20) {
      event_t e{};
      e.utime = s.utime;
      e.source = "zimp-sim";
      e.kind = "disturbance_start";
      e.text = "test push";
      log.write(channel::kEvent, e);
    }
  }
  return path;
}

nlohmann::json parse(const test::CommandResult& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not JSON: " << r.out << r.err;
    return {};
  }
}

TEST(CliCheck, CrossingLogGivesTheKnownVerdict) {
  const std::string dir = test::scratch_dir("check_crossing");
  const auto r = run_command(kZimp + " check " + write_crossing_log(dir) + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = parse(r);
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_DOUBLE_EQ(j["metrics"]["violation_percent"].get<double>(), 39.0);
  EXPECT_NEAR(j["metrics"]["min_margin_m"].get<double>(), 0.001, 1e-9);
  EXPECT_FALSE(j["metrics"]["fell"].get<bool>());
  EXPECT_TRUE(j["metrics"]["grf_effort_n"].is_null());  // no plans in this log
  for (const char* key : {"rms_pitch_deg", "rms_roll_deg"}) EXPECT_DOUBLE_EQ(j["metrics"][key].get<double>(), 0.0);
  bool found = false;
  for (const auto& i : j["invariants"]) {
    if (i["name"] == "violation_percent") {
      found = true;
      EXPECT_DOUBLE_EQ(i["value"].get<double>(), 39.0);
      EXPECT_DOUBLE_EQ(i["threshold"].get<double>(), 10.0);
      EXPECT_FALSE(i["pass"].get<bool>());
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(j["session"]["id"], "test-session");
}

TEST(CliCheck, ThresholdsFromTheSessionAndFromTheCommandLine) {
  const std::string dir = test::scratch_dir("check_thresholds");
  // The scenario the session carries allows 40 %: passes.
  const std::string log = write_crossing_log(dir, "name: crossing\nchecks:\n  window_start_s: 0\n  max_violation_percent: 40\n");
  auto r = run_command(kZimp + " check " + log + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // --scenario wins over the session's: 30 % fails.
  test::write_file(dir + "/strict.yaml", "name: strict\nchecks:\n  window_start_s: 0\n  max_violation_percent: 30\n");
  r = run_command(kZimp + " check " + log + " --scenario " + dir + "/strict.yaml --json");
  EXPECT_EQ(r.exit_code, 1);
  // A typo in a threshold is bad input naming the field, on one line.
  test::write_file(dir + "/typo.yaml", "checks:\n  max_violation_pct: 30\n");
  r = run_command(kZimp + " check " + log + " --scenario " + dir + "/typo.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("typo.yaml: checks.max_violation_pct"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(CliCheck, DamagedLogIsCheckedAroundTheDamage) {
  const std::string dir = test::scratch_dir("check_truncated");
  const std::string log = write_crossing_log(dir);
  const auto size = std::filesystem::file_size(log);
  std::filesystem::resize_file(log, size / 2);
  const auto r = run_command(kZimp + " check " + log + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;  // the first half never comes within 0.04 m of the edge
  const auto j = parse(r);
  EXPECT_EQ(j["metrics"]["violation_ticks"].get<long>(), 0);
  const long ticks = j["metrics"]["state_ticks"].get<long>();
  EXPECT_GT(ticks, 40);
  EXPECT_LT(ticks, 60);
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_NE(j["warnings"][0].get<std::string>().find("damaged"), std::string::npos);
  EXPECT_GT(j["log_stats"]["damaged_bytes"].get<long>(), 0);

  // Bytes overwritten in the middle: the events after the damage are still checked.
  std::filesystem::create_directories(dir + "/overwritten");
  const std::string log2 = write_crossing_log(dir + "/overwritten");
  {
    std::fstream f(log2, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(log2) / 3));
    // Zeros over several events, headers included. (0x5a bytes make recorder::LogReader's
    // decodes_exactly allocate for a huge count and throw bad_alloc: reported to recorder/.)
    const std::string junk(3000, '\0');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const auto r2 = run_command(kZimp + " check " + log2 + " --json");
  EXPECT_EQ(r2.exit_code, 1) << r2.err;
  const auto j2 = parse(r2);
  EXPECT_GT(j2["metrics"]["state_ticks"].get<long>(), 90);
  EXPECT_LT(j2["metrics"]["state_ticks"].get<long>(), 100);
  EXPECT_GT(j2["metrics"]["violation_ticks"].get<long>(), 30);  // the late, violating ticks are there
  EXPECT_FALSE(j2["warnings"].empty());
}

TEST(CliCheck, BadInputExitsTwoWithOneLine) {
  const std::string dir = test::scratch_dir("check_bad");
  auto r = run_command(kZimp + " check " + dir + "/missing.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.lcmlog"), std::string::npos) << r.err;
  test::write_file(dir + "/garbage.lcmlog", std::string(1000, 'x'));
  r = run_command(kZimp + " check " + dir + "/garbage.lcmlog --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("garbage.lcmlog"), std::string::npos) << r.err;
  {
    test::LogWriter w(dir + "/no_state.lcmlog");
    w.write(channel::kSimTruth, test::still_truth(1, 0, 0.0));
  }
  r = run_command(kZimp + " check " + dir + "/no_state.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ALIENGO_STATE"), std::string::npos) << r.err;
  EXPECT_EQ(run_command(kZimp + " check --help").exit_code, 0);
}

TEST(CliCheck, ReportPageReferencesFiguresThatExist) {
  const std::string dir = test::scratch_dir("check_report");
  const auto r = run_command(kZimp + " check " + write_crossing_log(dir) + " --report " + dir + "/report --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = parse(r);
  const std::string index = j["report"].get<std::string>();
  const std::string html = test::slurp(index);
  EXPECT_NE(html.find("FAIL"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // opens offline, nothing to fetch
  int images = 0;
  for (std::size_t pos = html.find("<img src=\""); pos != std::string::npos; pos = html.find("<img src=\"", pos + 1)) {
    const std::size_t start = pos + 10;
    const std::string file = html.substr(start, html.find('"', start) - start);
    EXPECT_GT(std::filesystem::file_size(dir + "/report/" + file), 1000u) << file;
    ++images;
  }
  EXPECT_EQ(images, 4);  // margin, ZMP path, attitude, distribution (no plans: no GRF figure)

  // Rendered by a browser with nothing from the network: the figures make the screenshot far
  // larger than a page of text alone (about 40 kB). Without chromium this fails, never skips
  // (scripts/bootstrap installs it).
  const auto shot = run_command(std::string(ZIMP_SOURCE_DIR) + "/checks/scripts/screenshot_report " + index + " " + dir + "/shot.png");
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  EXPECT_GT(std::filesystem::file_size(dir + "/shot.png"), 100000u);
}

// Base acceleration 0.3 sin(2 pi 0.5 t) + 0.2 sin(2 pi 1.0 t) along x, gait at 0.5 Hz.
TEST(CliAnalyzeFft, MarksTheGaitHarmonics) {
  const std::string dir = test::scratch_dir("fft");
  const RobotParams robot = test::test_robot();
  {
    test::LogWriter log(dir + "/gait.lcmlog");
    gait_t g{};
    g.utime = test::kStart_us;
    g.gait = "back_diagonal_crawl";
    g.step_frequency_hz = 0.5;
    g.duty_factor = 0.7;
    log.write(channel::kGait, g);
    for (int k = 0; k < 20 * 500; ++k) {
      aliengo_state_t s = test::standing_state(robot, k);
      const double t = k * 0.002;
      s.imu_accel[0] = 0.3 * std::sin(2 * M_PI * 0.5 * t) + 0.2 * std::sin(2 * M_PI * 1.0 * t);
      log.write(channel::kAliengoState, s);
    }
  }
  const auto r = run_command(kZimp + " analyze fft " + dir + "/gait.lcmlog --json --out " + dir + "/fig");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = parse(r);
  EXPECT_EQ(j["source"], "imu");
  EXPECT_NEAR(j["sample_rate_hz"].get<double>(), 500.0, 1e-6);
  EXPECT_NEAR(j["x"]["dominant_hz"].get<double>(), 0.5, 0.05);
  EXPECT_NEAR(j["x"]["harmonics"][0]["magnitude"].get<double>(), 0.3, 0.03);
  EXPECT_NEAR(j["x"]["harmonics"][1]["frequency_hz"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["x"]["harmonics"][1]["magnitude"].get<double>(), 0.2, 0.02);
  EXPECT_LT(j["y"]["harmonics"][0]["magnitude"].get<double>(), 1e-6);
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig/fft.png"));
  // Without a walking gait and without --step-frequency there is nothing to mark.
  {
    test::LogWriter log(dir + "/stand.lcmlog");
    for (int k = 0; k < 100; ++k) log.write(channel::kAliengoState, test::standing_state(robot, k));
  }
  const auto bad = run_command(kZimp + " analyze fft " + dir + "/stand.lcmlog");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("ZIMP_GAIT"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace zimp
