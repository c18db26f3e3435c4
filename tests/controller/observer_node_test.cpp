// The zimp-observer binary: --help, one-line errors, and one ZIMP_WRENCH per ALIENGO_STATE
// naming that state and the tick's ARM_STATE.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "cli/run_command.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"

namespace {

const std::string kObserver = ZIMP_OBSERVER;
const std::string kConfig = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/observer.yaml";

TEST(ObserverNode, HelpAndBadInput) {
  const auto help = zimp::test::run_command(kObserver + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--payload"), std::string::npos);
  const auto missing = zimp::test::run_command(kObserver + " --config /no/such/observer.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/no/such/observer.yaml"), std::string::npos) << missing.err;
  const auto regime = zimp::test::run_command(kObserver + " --config " + kConfig + " --regime xd");
  EXPECT_EQ(regime.exit_code, 2);
  EXPECT_NE(regime.err.find("--regime"), std::string::npos) << regime.err;
  EXPECT_EQ(std::count(regime.err.begin(), regime.err.end(), '\n'), 1);
}

struct Wrenches {
  std::vector<zimp::wrench_t> got;
  void on(const lcm::ReceiveBuffer*, const std::string&, const zimp::wrench_t* w) { got.push_back(*w); }
};

TEST(ObserverNode, AnswersEachStateWithOneWrenchNamingItsInputs) {
  zimp::LcmPortReservation port = zimp::LcmPortReservation::reserve();
  lcm::LCM lcm{port.url()};
  Wrenches col;
  lcm.subscribe(zimp::channel::kWrench, &Wrenches::on, &col);
  zimp::Process node = zimp::Process::start({"observer", {kObserver, "--config", kConfig, "--lcm-url", port.url()}, "", ""});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the node subscribe
  constexpr int kTicks = 20;
  for (int k = 0; k < kTicks; ++k) {
    zimp::arm_state_t arm{};
    arm.utime = k * 2000;
    arm.seq = k;
    arm.q[1] = -0.4;
    arm.q[2] = 1.0;
    zimp::aliengo_state_t s{};
    s.utime = k * 2000;
    s.seq = 100 + k;
    s.base_orientation[0] = 1;
    s.imu_accel[2] = 9.81;
    s.n_inputs = 0;
    lcm.publish(zimp::channel::kArmState, &arm);
    lcm.publish(zimp::channel::kAliengoState, &s);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (col.got.size() < static_cast<std::size_t>(k + 1) && std::chrono::steady_clock::now() < deadline) {
      lcm.handleTimeout(50);
    }
  }
  node.signal(SIGTERM);
  EXPECT_TRUE(node.wait().ok());
  ASSERT_EQ(col.got.size(), static_cast<std::size_t>(kTicks));
  for (int k = 0; k < kTicks; ++k) {
    const zimp::wrench_t& w = col.got[static_cast<std::size_t>(k)];
    EXPECT_EQ(w.utime, k * 2000);
    ASSERT_EQ(w.n_inputs, 2);
    EXPECT_EQ(w.inputs[0].channel, "ALIENGO_STATE");
    EXPECT_EQ(w.inputs[0].seq, 100 + k);
    EXPECT_EQ(w.inputs[1].channel, "ARM_STATE");
    EXPECT_EQ(w.inputs[1].seq, k);
    for (double f : w.force) EXPECT_TRUE(std::isfinite(f));
  }
}

}  // namespace
