// The `zimp log` verbs as a user runs them: JSON contracts, exit codes, one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"
#include "log_fixtures.hpp"

namespace zimp::test {
namespace {

const std::string kZimp = ZIMP_BINARY;

TEST(LogCli, InfoJsonHasTheStableFields) {
  const std::string dir = scratch_dir("cli_info");
  auto events = sample_events(41);
  write_log(dir + "/a.lcmlog", events);
  const auto r = run_command(kZimp + " log info " + dir + "/a.lcmlog --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["events"], 41);
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.08, 1e-9);
  EXPECT_EQ(j["damaged_bytes"], 0);
  EXPECT_EQ(j["channels"]["ARM_STATE"]["count"], 11);
  EXPECT_EQ(j["channels"]["ARM_STATE"]["gaps"], 0);
  EXPECT_NEAR(j["channels"]["ARM_STATE"]["rate_hz"].get<double>(), 10 / 0.08, 1e-6);
  EXPECT_EQ(j["channels"]["RAW_BYTES"]["count"], 10);
}

TEST(LogCli, InfoAndRepairOnATruncatedLog) {
  const std::string dir = scratch_dir("cli_repair");
  const auto events = sample_events(100);
  write_log(dir + "/a.lcmlog", events);
  auto bytes = file_bytes(dir + "/a.lcmlog");
  const std::size_t cut = events[60].offset + 10;  // mid-event 60
  bytes.resize(cut);
  put_file_bytes(dir + "/cut.lcmlog", bytes);

  const auto info = run_command(kZimp + " log info " + dir + "/cut.lcmlog --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["events"], 60);
  EXPECT_EQ(j["damaged_bytes"], 10);

  const auto rep = run_command(kZimp + " log repair " + dir + "/cut.lcmlog " + dir + "/fixed.lcmlog");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.out.find("recovered 60 events"), std::string::npos) << rep.out;
  EXPECT_EQ(read_all(dir + "/fixed.lcmlog").size(), 60u);

  const auto ver = run_command(kZimp + " log verify " + dir + "/cut.lcmlog --json");
  EXPECT_EQ(ver.exit_code, 1);
  EXPECT_FALSE(nlohmann::json::parse(ver.out)["ok"].get<bool>());
}

TEST(LogCli, FilterAndCutKeepWhatTheySay) {
  const std::string dir = scratch_dir("cli_filter");
  write_log(dir + "/a.lcmlog", sample_events(100));
  auto r = run_command(kZimp + " log filter " + dir + "/a.lcmlog " + dir + "/f.lcmlog.zst --channels 'ARM_.*|RAW_BYTES'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto got = read_all(dir + "/f.lcmlog.zst");
  EXPECT_EQ(got.size(), 50u);
  for (const auto& e : got) EXPECT_TRUE(e.channel == "ARM_STATE" || e.channel == "RAW_BYTES") << e.channel;
  r = run_command(kZimp + " log filter " + dir + "/a.lcmlog " + dir + "/g.lcmlog --channels 'ARM_.*' --invert");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_all(dir + "/g.lcmlog").size(), 75u);
  // utimes are 5 s + 2 ms * i for zimp events; raw events are cut by their receive time.
  r = run_command(kZimp + " log cut " + dir + "/f.lcmlog.zst " + dir + "/c.lcmlog --from 5000000 --to 5040000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  got = read_all(dir + "/c.lcmlog");
  EXPECT_EQ(got.size(), 5u);  // ARM_STATE i = 0, 4, 8, 12, 16
}

TEST(LogCli, BadInputExitsTwoWithOneLine) {
  const std::string dir = scratch_dir("cli_bad");
  auto r = run_command(kZimp + " log info " + dir + "/missing.lcmlog");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.lcmlog: cannot open"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  write_log(dir + "/a.lcmlog", sample_events(4));
  r = run_command(kZimp + " log filter " + dir + "/a.lcmlog " + dir + "/b.lcmlog --channels '('");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--channels"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace zimp::test
