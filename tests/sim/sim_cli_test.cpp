// zimp-sim as a user runs it: --help, a bad config file named, damaged command packets refused,
// and `zimp analyze tf-validate`'s JSON.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run_command.hpp"
#include "zimp/aliengo_command_t.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"
#include "zimp/event_t.hpp"

namespace zimp::test {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

TEST(SimCli, NodeHelpAndBadArmExitTwo) {
  const std::string sim = ZIMP_SIM_BINARY;
  const CommandResult help = run_command(sim + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--lcm-url"), std::string::npos);
  // An arm with negative stiffness: the arm file's field, exit 2, one line.
  const std::string dir = scratch_dir("sim_bad_arm");
  std::string arm = slurp(kConfigs + "/arm.yaml");
  arm.replace(arm.find("stiffness: [5.0, 15.0, 5.0]"), 27, "stiffness: [5.0, -15.0, 5.0]");
  std::ofstream(dir + "/arm.yaml") << arm;
  std::ofstream(dir + "/s.yaml") << "scenario:\n  name: bad\n  robot: " << kConfigs << "/aliengo.yaml\n  arm: arm.yaml\n  controller: "
                                 << kConfigs << "/controller.yaml\n  payload: 2.5\n  regime: cd\n  duration: 1\n";
  for (const std::string& cmd : {sim + " --config " + dir + "/s.yaml", std::string(ZIMP_BINARY) + " session --scenario " + dir +
                                                                           "/s.yaml --out " + dir + "/out --json"}) {
    const CommandResult r = run_command(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find("arm.spring_sets[0].stiffness"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

struct EventCollector {
  std::vector<event_t> events;
  void on(const lcm::ReceiveBuffer*, const std::string&, const event_t* e) { events.push_back(*e); }
};

TEST(SimCli, NodeRefusesDamagedCommandPacketsAndRunsOn) {
  // Realtime, 1 s: the node runs on its own clock whatever arrives on ALIENGO_COMMAND.
  const std::string dir = scratch_dir("sim_damaged_packets");
  std::ofstream(dir + "/s.yaml") << "scenario:\n  name: damaged\n  robot: " << kConfigs << "/aliengo.yaml\n  arm: " << kConfigs
                                 << "/arm.yaml\n  controller: " << kConfigs
                                 << "/controller.yaml\n  payload: 2.5\n  regime: cd\n  duration: 1.0\n  timing: realtime\n";
  const auto port = LcmPortReservation::reserve();
  const std::string url = port.url();
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  EventCollector col;
  lcm.subscribe(channel::kEvent, &EventCollector::on, &col);
  const std::string sim = ZIMP_SIM_BINARY;
  Process node = Process::start({"sim", {sim, "--config", dir + "/s.yaml", "--lcm-url", url}, "", ""});
  aliengo_command_t c{};
  c.n_inputs = 0;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  for (std::size_t i = bytes.size() - 4; i < bytes.size(); ++i) bytes[i] = 0x5a;  // n_inputs = 1.5 G
  for (int k = 0; k < 400 && node.running(); ++k) {
    lcm.publish(channel::kAliengoCommand, bytes.data(), static_cast<unsigned>(bytes.size()));
    lcm.handleTimeout(10);
  }
  const ExitStatus status = node.wait();
  while (lcm.handleTimeout(100) > 0) {
  }
  EXPECT_TRUE(status.ok()) << status.describe();
  const auto kind_is = [&](const std::string& kind) {
    return std::find_if(col.events.begin(), col.events.end(), [&](const event_t& e) { return e.kind == kind; });
  };
  EXPECT_NE(kind_is("message_refused"), col.events.end());
  const auto end = kind_is("sim_end");
  ASSERT_NE(end, col.events.end());
  EXPECT_NE(end->text.find("damaged command packets refused"), std::string::npos) << end->text;
}

TEST(SimCli, TfValidatePrintsOneJsonDocument) {
  const std::string dir = scratch_dir("tf_validate_cli");
  const CommandResult r = run_command(std::string(ZIMP_BINARY) + " analyze tf-validate --payload 2.5 --regime cd --sweep-seconds 6 --out " +
                                      dir + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["match_percent"].is_number());
  EXPECT_EQ(j["bands"].size(), 10u);
  EXPECT_DOUBLE_EQ(j["paper_match_percent"].get<double>(), 75.0);
  EXPECT_TRUE(fs::exists(dir + "/tf_validate.png"));
  const CommandResult bad = run_command(std::string(ZIMP_BINARY) + " analyze tf-validate --payload 2.5 --regime xd --json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--regime"), std::string::npos);
}

}  // namespace
}  // namespace zimp::test
