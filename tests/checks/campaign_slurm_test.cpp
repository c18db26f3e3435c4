// The Slurm backend against stand-ins for sbatch and squeue: what is submitted (one array of the
// runs without a result), the tasks run by the batch script it writes, collect's aggregate and
// its missing sessions, and bad input. tests/checks/slurm_localhost_test.sh runs it on real Slurm.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"
#include "campaign_fixture.hpp"

namespace zimp {
namespace {

namespace fs = std::filesystem;
using test::run_command;
const std::string kZimp = ZIMP_BINARY;
const std::string kFake = FAKE_SESSION;

// bin/sbatch records its arguments (one per line, then "--") and prints job id 42, or refuses
// with $FAKE_SBATCH_REFUSE; bin/squeue prints the file `queue` ("JOB TASK STATE" lines).
std::string fake_slurm(const std::string& dir) {
  fs::create_directories(dir + "/bin");
  test::write_file(dir + "/bin/sbatch", "#!/bin/sh\n"
                                        "if [ -n \"$FAKE_SBATCH_REFUSE\" ]; then echo \"sbatch: error: $FAKE_SBATCH_REFUSE\" >&2; exit 1; fi\n"
                                        "printf '%s\\n' \"$@\" -- >>" + dir + "/sbatch_calls\necho 42\n");
  // squeue fails while the file `squeue_failures` has lines left, eating one per call.
  test::write_file(dir + "/bin/squeue", "#!/bin/sh\nf=" + dir + "/squeue_failures\n"
                                        "if [ -s \"$f\" ]; then sed -i 1d \"$f\"; echo 'squeue: error: Socket timed out' >&2; exit 1; fi\n"
                                        "cat " + dir + "/queue 2>/dev/null\nexit 0\n");
  fs::permissions(dir + "/bin/sbatch", fs::perms::owner_all);
  fs::permissions(dir + "/bin/squeue", fs::perms::owner_all);
  return "PATH=" + dir + "/bin:$PATH ";
}

std::vector<std::string> last_sbatch_call(const std::string& dir) {
  std::istringstream in(test::slurp(dir + "/sbatch_calls"));
  std::vector<std::string> call, last;
  for (std::string line; std::getline(in, line);) {
    if (line == "--") {
      last = call;
      call.clear();
    } else {
      call.push_back(line);
    }
  }
  return last;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// What Slurm does for array task `index`: run the batch script with SLURM_ARRAY_TASK_ID set.
int run_array_task(const std::string& script, int index) {
  return run_command("SLURM_ARRAY_TASK_ID=" + std::to_string(index) + " sh " + script).exit_code;
}

TEST(CampaignSlurm, SubmitsTheRunsWithoutAResultAsOneArrayAndCollectsTheLocalAggregate) {
  const std::string dir = test::scratch_dir("campaign_slurm");
  const std::string file = test::write_campaign(dir);
  const std::string env = fake_slurm(dir);
  const std::string out = dir + "/out", session = " --session-command '" + kFake + " --scenario {scenario} --out {out}'";
  const std::string submit = env + kZimp + " campaign " + file + " --backend slurm --out " + out + " --json" + session;

  auto r = run_command(submit + " --partition short --sbatch-arg=--time=5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["job_id"], "42");
  EXPECT_EQ(j["array"], "0-7");
  EXPECT_EQ(j["submitted"], 8);
  auto call = last_sbatch_call(dir);
  ASSERT_FALSE(call.empty());
  EXPECT_TRUE(has(call, "--array=0-7"));
  EXPECT_TRUE(has(call, "--partition=short"));
  EXPECT_TRUE(has(call, "--time=5"));
  const std::string script = call.back();
  EXPECT_EQ(script, out + "/slurm/array.sh");
  EXPECT_NE(test::slurp(script).find("campaign task '" + out + "' --index \"$SLURM_ARRAY_TASK_ID\""), std::string::npos);

  // Six of the eight tasks ran; collect names the other two and exits 1.
  for (int i : {0, 1, 2, 4, 5, 7}) EXPECT_EQ(run_array_task(script, i), 0) << i;
  r = run_command(kZimp + " campaign collect " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("missing: regime-ud_payload-5_seed-2: not run"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing: regime-cd_payload-5_seed-1: not run"), std::string::npos) << r.out;

  // Task 6 is still running in job 42: a second submit sends only task 3.
  test::write_file(dir + "/queue", "42 6 RUNNING\n7 0 RUNNING\n");
  r = run_command(submit + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["array"], "3");
  EXPECT_EQ(j["finished"], 6);
  EXPECT_EQ(j["queued"], 1);
  EXPECT_TRUE(has(last_sbatch_call(dir), "--array=3%2"));  // --jobs: tasks at once

  // Once all have run, the aggregate is the local backend's; --wait rides out squeue timing out twice.
  test::write_file(dir + "/queue", "");
  test::write_file(dir + "/squeue_failures", "1\n2\n");
  for (int i : {3, 6}) EXPECT_EQ(run_array_task(script, i), 0) << i;
  r = run_command(env + kZimp + " campaign collect " + out + " --wait --poll 0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;  // two retries, one progress line
  EXPECT_NE(r.err.find("zimp campaign collect: squeue: error: Socket timed out (retrying)"), std::string::npos) << r.err;
  const auto collected = nlohmann::json::parse(r.out);
  EXPECT_TRUE(collected["missing"].empty());
  EXPECT_NE(r.err.find("8/8 sessions, 0 failed, 0 running, 0 pending"), std::string::npos) << r.err;
  r = run_command(kZimp + " campaign " + file + " --jobs 2 --out " + dir + "/local --json" + session);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(collected["rows"], nlohmann::json::parse(r.out)["rows"]);
  EXPECT_TRUE(fs::exists(out + "/violin.png"));

  // Nothing left: no job.
  const std::string calls = test::slurp(dir + "/sbatch_calls");
  r = run_command(submit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["job_id"].is_null());
  EXPECT_EQ(test::slurp(dir + "/sbatch_calls"), calls);
}

TEST(CampaignSlurm, AFailedTaskIsNamedByCollect) {
  const std::string dir = test::scratch_dir("campaign_slurm_fail");
  const std::string env = fake_slurm(dir);
  const std::string out = dir + "/out";
  ASSERT_EQ(run_command(env + kZimp + " campaign " + test::write_campaign(dir) + " --backend slurm --out " + out +
                        " --session-command '" + kFake + " --scenario {scenario} --out {out}'")
                .exit_code,
            0);
  for (int i = 0; i < 8; ++i) {
    const int code = run_command("FAKE_SESSION_FAIL_PAYLOAD=5 SLURM_ARRAY_TASK_ID=" + std::to_string(i) + " sh " + out + "/slurm/array.sh").exit_code;
    EXPECT_EQ(code, i % 4 >= 2 ? 1 : 0) << i;  // payload 5: runs 2, 3, 6, 7
  }
  const auto r = run_command(kZimp + " campaign collect " + out + " --json");
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["failures"].size(), 4u);
  EXPECT_EQ(j["failures"][0]["run"], "regime-ud_payload-5_seed-1");
  EXPECT_NE(j["failures"][0]["error"].get<std::string>().find("asked to fail"), std::string::npos);
  EXPECT_TRUE(j["missing"].empty());
  EXPECT_EQ(test::row(j, "ud", "2")["checked"], 2);
}

void expect_one_line(const test::CommandResult& r, const std::string& text) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
}

TEST(CampaignSlurm, BadInputExitsTwoWithOneLine) {
  const std::string dir = test::scratch_dir("campaign_slurm_bad");
  const std::string file = test::write_campaign(dir);
  expect_one_line(run_command("PATH=" + dir + "/nowhere " + kZimp + " campaign " + file + " --backend slurm --out " + dir + "/a"),
                  "sbatch: not found on PATH");
  const std::string env = fake_slurm(dir);
  expect_one_line(run_command("FAKE_SBATCH_REFUSE='invalid partition specified: nope' " + env + kZimp + " campaign " + file +
                              " --backend slurm --partition nope --out " + dir + "/b"),
                  "sbatch refused the job array: sbatch: error: invalid partition specified: nope");
  expect_one_line(run_command(kZimp + " campaign task " + dir + "/b --index 8"), "--index 8 is outside the grid of 8 runs");
  expect_one_line(run_command(kZimp + " campaign collect " + dir + "/nothing"), "not a campaign folder");
  ASSERT_EQ(run_command(kZimp + " campaign " + file + " --list --out " + dir + "/c").exit_code, 0);
  fs::create_directories(dir + "/c/slurm");
  test::write_file(dir + "/c/campaign.yaml", test::slurp(file));
  test::write_file(dir + "/c/campaign.json", "{\"file\": \"" + file + "\"}");
  expect_one_line(run_command(kZimp + " campaign collect " + dir + "/c --wait"), "no Slurm submission to wait for");
  // squeue failing for good ends the wait with its error.
  test::write_file(dir + "/c/slurm/jobs.json", R"([{"job_id": "42"}])");
  test::write_file(dir + "/squeue_failures", "1\n2\n3\n4\n5\n");
  const auto r = run_command(env + kZimp + " campaign collect " + dir + "/c --wait --poll 0.01");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("zimp: squeue: error: Socket timed out"), std::string::npos) << r.err;
  expect_one_line(run_command(kZimp + " campaign"), "a campaign FILE is required");
}

}  // namespace
}  // namespace zimp
