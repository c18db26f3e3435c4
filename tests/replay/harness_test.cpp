// The harness's start-up handshake (common/node_ready.hpp): the next node starts once one says
// `ready`; a node that never says it is named and killed after the start-up timeout, and the run
// ends there with no process left.
#include "zimp/replay/harness.hpp"

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../cli/run_command.hpp"

namespace zimp::test {
namespace {

// A node that runs until stopped; `--lcm-url URL`, which the harness appends, goes to sh's $1.
replay::NodeSpec shell_node(const std::string& name, const std::string& script, bool says_ready, bool finishes) {
  replay::NodeSpec n;
  n.name = name;
  n.argv = {"sh", "-c", script, "sh"};
  n.finishes_run = finishes;
  n.says_ready = says_ready;
  return n;
}

replay::HarnessOptions options(const std::string& dir) {
  replay::HarnessOptions o;
  o.out_dir = dir;
  o.recorder.output = dir + "/run.lcmlog";
  o.startup_timeout_s = 1.0;
  o.stop_grace_s = 1.0;
  return o;
}

TEST(HarnessStartup, TheNextNodeStartsOnceTheFirstSaysReady) {
  const std::string dir = scratch_dir("harness_ready");
  replay::HarnessOptions o = options(dir);
  // The first says ready after 0.2 s; the second, which ends the run, checks it was started after.
  o.nodes = {shell_node("talker", "sleep 0.2; touch " + dir + "/said; echo ready; exec sleep 30", true, false),
             shell_node("finisher", "test -e " + dir + "/said", false, true)};
  const replay::HarnessResult r = replay::run_harness(o);
  EXPECT_EQ(r.failure, "");
}

TEST(HarnessStartup, ANodeThatNeverSaysReadyIsNamedAndKilled) {
  const std::string dir = scratch_dir("harness_never_ready");
  replay::HarnessOptions o = options(dir);
  o.nodes = {shell_node("mute", "exec sleep 30", true, false), shell_node("finisher", "exit 0", false, true)};
  const auto t0 = std::chrono::steady_clock::now();
  const replay::HarnessResult r = replay::run_harness(o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.failure.rfind("mute: never said it was ready in 1 s; killed", 0), 0u) << r.failure;
  ASSERT_EQ(r.nodes.size(), 2u);
  EXPECT_EQ(r.nodes[1].pid, -1) << "the node after it was started";
  ASSERT_GT(r.nodes[0].pid, 0);
  EXPECT_NE(::kill(r.nodes[0].pid, 0), 0) << "the mute node outlived the run";
  EXPECT_LT(took, 10.0);
}

// A node that stops in order (a bridge lying the robot down on SIGINT) keeps its own stop grace
// when the run fails, where the others get the harness's second: it ends by itself, not killed.
TEST(HarnessStop, ANodeThatStopsInOrderGetsItsGraceWhenTheRunFails) {
  const std::string dir = scratch_dir("harness_stop_in_order");
  replay::HarnessOptions o = options(dir);
  replay::NodeSpec slow = shell_node("bridge", "trap 'sleep 1.5; touch " + dir + "/down; exit 0' INT; while :; do sleep 0.05; done",
                                     false, false);
  slow.stop_grace_s = 4.0;
  slow.stops_in_order = true;
  o.nodes = {slow, shell_node("failer", "sleep 0.3; exit 3", false, true)};
  const replay::HarnessResult r = replay::run_harness(o);
  EXPECT_NE(r.failure, "");
  ASSERT_EQ(r.nodes.size(), 2u);
  ASSERT_TRUE(r.nodes[0].status.has_value());
  EXPECT_EQ(r.nodes[0].status->signal, 0) << r.nodes[0].status->describe();
  EXPECT_EQ(r.nodes[0].status->code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/down"));
}

}  // namespace
}  // namespace zimp::test
