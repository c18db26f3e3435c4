// The zimp-controller binary as the session runner uses it: --help, one-line errors, and the
// lockstep contract (one ALIENGO_COMMAND per ALIENGO_STATE, naming it).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "cli/run_command.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"
#include "zimp/channels.hpp"

namespace {

const std::string kController = ZIMP_CONTROLLER;
const std::string kConfig = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/controller.yaml";

TEST(ControllerNode, HelpExitsZero) {
  const auto r = zimp::test::run_command(kController + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--config"), std::string::npos);
  EXPECT_NE(r.out.find("--lcm-url"), std::string::npos);
}

TEST(ControllerNode, BadInputIsOneLineAndExitTwo) {
  const auto missing = zimp::test::run_command(kController);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;

  const std::string dir = zimp::test::scratch_dir("controller_node");
  std::string text = zimp::test::slurp(kConfig);
  text.replace(text.find("horizon: 20"), 11, "horizon: -3");
  zimp::test::write_file(dir + "/controller.yaml", text);
  zimp::test::write_file(dir + "/arm.yaml", zimp::test::slurp(ZIMP_SOURCE_DIR "/datasets/configs/arm.yaml"));  // static_arm.arm_config
  const auto bad = zimp::test::run_command(kController + " --config " + dir + "/controller.yaml --robot " +
                                           ZIMP_SOURCE_DIR "/datasets/configs/aliengo.yaml --gait " + ZIMP_SOURCE_DIR
                                           "/datasets/configs/gait_circular_crawl_df07.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("controller.mpc.horizon"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
}

struct Collector {
  std::vector<zimp::aliengo_command_t> commands;
  std::vector<zimp::event_t> events;
  void on(const lcm::ReceiveBuffer*, const std::string&, const zimp::aliengo_command_t* c) { commands.push_back(*c); }
  void on_event(const lcm::ReceiveBuffer*, const std::string&, const zimp::event_t* e) { events.push_back(*e); }
};

// zimp-controller on a port of the test's own, with a listener for its commands and events.
struct RunningController {
  zimp::LcmPortReservation port = zimp::LcmPortReservation::reserve();
  lcm::LCM lcm{port.url()};
  Collector col;
  zimp::Process node = zimp::Process::start({"controller", {kController, "--config", kConfig, "--lcm-url", port.url()}, "", ""});

  RunningController() {
    lcm.subscribe(zimp::channel::kAliengoCommand, &Collector::on, &col);
    lcm.subscribe(zimp::channel::kEvent, &Collector::on_event, &col);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the node subscribe
  }
  void wait_for_commands(std::size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (col.commands.size() < n && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(50);
  }
  // SIGTERM; true when the node exited 0.
  bool stop() {
    node.signal(SIGTERM);
    return node.wait().ok();
  }
};

zimp::aliengo_state_t standing_state() {
  zimp::aliengo_state_t s{};
  s.base_position[2] = 0.36;
  s.base_orientation[0] = 1;
  for (int i = 0; i < 12; ++i) s.q[i] = (i % 3 == 0) ? 0.0 : (i % 3 == 1 ? 0.9 : -1.8);
  s.n_inputs = 0;
  return s;
}

TEST(ControllerNode, SurvivesDamagedPacketsOnEveryChannel) {
  // On the robot anything can arrive on a channel; the node must refuse it and go on. LCM's
  // typed decode would resize to an overwritten array count and end the process.
  RunningController node;
  ASSERT_TRUE(node.node.running());
  ASSERT_TRUE(node.lcm.good());

  zimp::aliengo_state_t s = standing_state();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(s.getEncodedSize()));
  s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  for (std::size_t i = bytes.size() - 4; i < bytes.size(); ++i) bytes[i] = 0x5a;  // n_inputs = 1.5 G
  // SIM_TRUTH too: the controller does not subscribe it (truth is for the checks), so nothing is refused there.
  for (const char* channel : {zimp::channel::kAliengoState, zimp::channel::kArmState, zimp::channel::kWrench,
                              zimp::channel::kSimTruth, zimp::channel::kTeleop, zimp::channel::kTerrain}) {
    node.lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  s.seq = 0;
  s.utime = 1'000'000;
  node.lcm.publish(zimp::channel::kAliengoState, &s);
  node.wait_for_commands(1);
  EXPECT_TRUE(node.stop());
  const Collector& col = node.col;
  ASSERT_EQ(col.commands.size(), 1u);
  EXPECT_EQ(col.commands[0].utime, 1'000'000);
  const auto refused = std::count_if(col.events.begin(), col.events.end(),
                                     [](const zimp::event_t& e) { return e.kind == "message_refused"; });
  EXPECT_EQ(refused, 5);  // one per damaged packet on a subscribed channel, each channel named in its text
  for (const zimp::event_t& e : col.events) EXPECT_EQ(e.text.find(zimp::channel::kSimTruth), std::string::npos) << e.text;
}

TEST(ControllerNode, AnswersEachStateWithOneCommandNamingIt) {
  RunningController node;
  ASSERT_TRUE(node.node.running());
  ASSERT_TRUE(node.lcm.good());

  zimp::aliengo_state_t s = standing_state();
  const int n = 5;
  for (int k = 0; k < n; ++k) {
    s.seq = k;
    s.utime = 1'000'000 + 2000 * k;
    node.lcm.publish(zimp::channel::kAliengoState, &s);
    node.wait_for_commands(static_cast<std::size_t>(k + 1));
  }
  EXPECT_TRUE(node.stop());
  const Collector& col = node.col;
  ASSERT_EQ(col.commands.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto& c = col.commands[static_cast<std::size_t>(k)];
    EXPECT_EQ(c.utime, 1'000'000 + 2000 * k);
    ASSERT_GE(c.n_inputs, 1);
    EXPECT_EQ(c.inputs[0].channel, zimp::channel::kAliengoState);
    EXPECT_EQ(c.inputs[0].seq, k);
    EXPECT_EQ(c.mode, int8_t{zimp::aliengo_command_t::MODE_STAND});
  }
}

}  // namespace
