// `zimp session` as a user runs it: two lockstep sessions at once (private LCM URLs) give
// identical logs, and bad scenarios stop with exit code 2 naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "../cli/run_command.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/event_t.hpp"
#include "zimp/plan_t.hpp"
#include "zimp/wrench_t.hpp"
#include "zimp/recorder/log_reader.hpp"

namespace zimp::test {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

// With the stock observer unless `observer` is empty (no zimp-observer runs).
std::string write_scenario(const std::string& dir, const std::string& extra,
                           const std::string& controller = kConfigs + "/controller.yaml",
                           const std::string& observer = kConfigs + "/observer.yaml") {
  fs::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << "scenario:\n  name: test_session\n  robot: " << kConfigs << "/aliengo.yaml\n  arm: " << kConfigs
                      << "/arm.yaml\n  controller: " << controller << (observer.empty() ? "" : "\n  observer: " + observer)
                      << "\n  payload: 2.5\n  regime: cd\n  duration: 3.0\n  timing: lockstep\n" << extra;
  return path;
}

// The state (seq) a message names, or -1.
template <typename T>
std::int64_t state_seq(const std::string& bytes) {
  T m;
  m.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  for (const input_ref_t& r : m.inputs) {
    if (r.channel == channel::kAliengoState) return r.seq;
  }
  return -1;
}

struct Message {
  std::string channel;
  std::string bytes;
};

// Every message except LCM's own self-test; ZIMP_SESSION without its session id (it names the
// output folder, so two sessions differ there by design) and its utime (the recorder writes the
// event and stamps it with its wall clock, like a receive timestamp).
std::vector<Message> messages(const std::string& log) {
  recorder::LogReader reader(log);
  std::vector<Message> out;
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel == "LCM_SELF_TEST") continue;
    std::string bytes(reinterpret_cast<const char*>(ev->data), ev->size);
    if (ev->channel == channel::kSession) {
      session_t s;
      s.decode(ev->data, 0, static_cast<int>(ev->size));
      s.session_id.clear();
      s.utime = 0;
      bytes.assign(static_cast<std::size_t>(s.getEncodedSize()), '\0');
      s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    } else if (ev->channel == channel::kPlan) {
      plan_t p;  // solve_time_s is a measurement of the machine, not of the run
      p.decode(ev->data, 0, static_cast<int>(ev->size));
      p.solve_time_s = 0.0;
      bytes.assign(static_cast<std::size_t>(p.getEncodedSize()), '\0');
      p.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    }
    out.push_back({std::string(ev->channel), bytes});
  }
  return out;
}

using Streams = std::map<std::string, std::vector<std::string>>;

// Each channel's messages in the order its publisher sent them.
Streams by_channel(const std::vector<Message>& log) {
  Streams out;
  for (const Message& m : log) out[m.channel].push_back(m.bytes);
  return out;
}

// Channel by channel, bit for bit: each publisher's stream is the run's. The interleaving of
// different publishers' messages is the order the recorder's socket received them, which the
// kernel decides (a state's multicast can reach the observer, and the observer's wrench the
// recorder, before the state itself reaches the recorder): replay never relies on it (every
// output names its inputs; ../shared/DESIGN.md "Determinism").
void expect_same_streams(const Streams& a, const Streams& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, stream] : a) {
    const auto other = b.find(name);
    ASSERT_NE(other, b.end()) << name;
    ASSERT_EQ(stream.size(), other->second.size()) << name;
    for (std::size_t i = 0; i < stream.size(); ++i) ASSERT_TRUE(stream[i] == other->second[i]) << name << " message " << i;
  }
}

TEST(Session, TwoLockstepRunsAtOnceGiveIdenticalLogs) {
  const std::string dir = scratch_dir("session_determinism");
  const std::string scenario = write_scenario(
      dir, "  disturbances:\n    - {type: impulse_train, start: 0.5, amplitude: 30, count: 3, pulse_width: 0.2, period: 0.8}\n"
           "  noise: {seed: 5, joint_position: 0.001, gyro: 0.002}\n");
  const std::string zimp = ZIMP_BINARY;
  const CommandResult r = run_command("(" + zimp + " session --execution processes --scenario " + scenario + " --out " + dir +
                                      "/a --json > " + dir + "/a.json & " + zimp + " session --execution processes --scenario " +
                                      scenario + " --out " + dir + "/b --json > " +
                                      dir + "/b.json; wait)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(dir + "/a.json"));
  const auto b = nlohmann::json::parse(slurp(dir + "/b.json"));
  EXPECT_NE(a["lcm_url"], b["lcm_url"]);
  EXPECT_EQ(a["fell"], false);
  EXPECT_DOUBLE_EQ(a["sim_time_s"].get<double>(), 3.0);
  EXPECT_GT(a["wall_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(a.contains("mean_forward_speed_mps"));

  const std::vector<Message> ma = messages(a["log"]), mb = messages(b["log"]);
  ASSERT_EQ(ma.size(), mb.size());
  Streams by_channel_a = by_channel(ma);
  expect_same_streams(by_channel_a, by_channel(mb));
  if (HasFatalFailure()) return;
  const std::size_t states = by_channel_a[channel::kAliengoState].size(), commands = by_channel_a[channel::kAliengoCommand].size(),
                    events = by_channel_a[channel::kEvent].size(), wrenches = by_channel_a[channel::kWrench].size();
  EXPECT_EQ(ma.front().channel, channel::kSession);
  EXPECT_EQ(states, 1501u);  // 3 s at 500 Hz and the initial state
  EXPECT_EQ(commands, 1501u);
  EXPECT_EQ(wrenches, 1501u);  // zimp-observer answered every state
  EXPECT_GE(events, 6u);  // three pulses, each start and end
  EXPECT_TRUE(fs::exists(a["manifest"].get<std::string>()));
  EXPECT_TRUE(fs::exists(dir + "/a/session.json"));
  EXPECT_TRUE(fs::exists(dir + "/a/terrain.bt"));
}

// The stock controller config without its solve deadline: a solve the machine delays past 20 ms
// holds the plan in one run and not in the other, so two runs compared bit for bit run without it
// (a replay reads the recorded solve times instead: replay/).
std::string controller_without_deadline(const std::string& dir, const std::string& wrench_source = "static_arm") {
  std::string text = slurp(kConfigs + "/controller.yaml");
  const std::string source = "wrench_source: static_arm";
  text.replace(text.find(source), source.size(), "wrench_source: " + wrench_source);
  for (const std::string file : {"robot_config: ", "gait_config: ", "arm_config: "}) {
    const std::size_t at = text.find(file) + file.size();
    text.insert(at, kConfigs + "/");
  }
  const std::string deadline = "solve_deadline_s: ";
  const std::size_t at = text.find(deadline) + deadline.size();
  text.replace(at, text.find(' ', at) - at, "0");
  const std::string path = dir + "/controller_no_deadline.yaml";
  std::ofstream(path) << text;
  return path;
}

// The in-process execution (the default for lockstep) writes the log the node binaries write:
// each channel message for message, byte for byte (expect_same_streams), on a walk with pulses
// and sensor noise, the controller
// taking zimp-observer's wrench (wrench_source: observer): in both, each tick's plan uses the
// wrench of its own tick (the harness has the controller wait for it).
TEST(Session, InProcessAndProcessesGiveTheSameLog) {
  const std::string dir = scratch_dir("session_in_process");
  fs::create_directories(dir);
  const std::string scenario = write_scenario(
      dir, "  gait: " + kConfigs + "/gait_back_diagonal_crawl_df08.yaml\n  forward_speed: 0.1\n  walk_start: 0.5\n"
           "  disturbances:\n    - {type: impulse_train, start: 1.5, amplitude: 30, count: 2, pulse_width: 0.2, period: 0.6}\n"
           "  noise: {seed: 7, joint_position: 0.001, gyro: 0.002}\n",
      controller_without_deadline(dir, "observer"));
  const std::string zimp = ZIMP_BINARY;
  CommandResult r = run_command(zimp + " session --scenario " + scenario + " --out " + dir + "/in --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto in = nlohmann::json::parse(r.out);
  r = run_command(zimp + " session --execution processes --scenario " + scenario + " --out " + dir + "/proc --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto proc = nlohmann::json::parse(r.out);
  EXPECT_EQ(in["execution"], "in_process");
  EXPECT_EQ(proc["execution"], "processes");
  EXPECT_GT(in["real_time_factor"].get<double>(), 0.0);

  std::vector<Message> mi = messages(in["log"]), mp = messages(proc["log"]);
  // The session event differs by what ran (its builds); everything after it is the same.
  ASSERT_FALSE(mi.empty());
  ASSERT_EQ(mi.front().channel, channel::kSession);
  mi.erase(mi.begin());
  mp.erase(mp.begin());
  ASSERT_EQ(mi.size(), mp.size());
  const Streams streams = by_channel(mi);
  expect_same_streams(streams, by_channel(mp));
  if (HasFatalFailure()) return;
  std::map<std::int64_t, std::int64_t> wrench_state;  // wrench seq -> the state it was computed from
  for (const std::string& bytes : streams.at(channel::kWrench)) {
    wrench_t w;
    w.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
    wrench_state[w.seq] = state_seq<wrench_t>(bytes);
  }
  std::size_t plans = 0, plans_with_wrench = 0;
  for (const std::string& bytes : streams.at(channel::kPlan)) {
    ++plans;
    plan_t p;
    p.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
    for (const input_ref_t& ref : p.inputs) {
      if (ref.channel != channel::kWrench) continue;
      ++plans_with_wrench;
      EXPECT_EQ(wrench_state.at(ref.seq), state_seq<plan_t>(bytes)) << "plan seq " << p.seq;
    }
  }
  EXPECT_GT(plans, 50u);  // it walked
  EXPECT_EQ(plans_with_wrench, plans);
}

TEST(Session, BadScenariosExitTwoNamingTheField) {
  const std::string dir = scratch_dir("session_bad");
  const std::string zimp = ZIMP_BINARY;
  struct Case {
    std::string extra;
    std::string field;
  };
  for (const Case& c : {Case{"  disturbances:\n    - {type: shove, start: 1}\n", "scenario.disturbances[0].type"},
                        Case{"  terrain: {type: file, file: missing_map.csv}\n", "scenario.terrain.file"}}) {
    const std::string scenario = write_scenario(dir, c.extra);
    const CommandResult r = run_command(zimp + " session --scenario " + scenario + " --out " + dir + "/out --json");
    EXPECT_EQ(r.exit_code, 2) << c.field;
    EXPECT_TRUE(r.out.empty());
    EXPECT_NE(r.err.find(c.field), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace zimp::test
