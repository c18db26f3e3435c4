// `zimp session` when a node fails: the controller killed mid-walk, the controller hanging
// (SIGSTOP), the sim killed, the observer killed or hanging. Each ends the session within a few seconds with exit 1 naming the
// node and how it ended, the log up to then intact and readable, and no process left; and
// `zimp session` itself killed with SIGKILL leaves none of its nodes running.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../cli/run_command.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"
#include "zimp/recorder/log_reader.hpp"

namespace zimp::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kConfigs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Alive: a process that exists and is not a zombie (a killed child whose parent is gone may wait
// as one for a reaper that never comes in a container).
bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const std::size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z' && stat[paren + 2] != 'X';
}

bool all_gone_within(const std::vector<pid_t>& pids, double seconds) {
  const auto start = Clock::now();
  while (since(start) < seconds) {
    if (std::none_of(pids.begin(), pids.end(), alive)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// pgrep -P PID: the children of a process.
std::vector<pid_t> children_of(pid_t parent) {
  const CommandResult r = run_command("pgrep -P " + std::to_string(parent));
  std::vector<pid_t> pids;
  std::istringstream in(r.out);
  for (pid_t p; in >> p;) pids.push_back(p);
  return pids;
}

// A walking lockstep session, long enough never to end by itself while a test runs.
std::string walking_scenario(const std::string& dir) {
  const std::string path = dir + "/walk.yaml";
  std::ofstream(path) << "scenario:\n  name: fault\n  robot: " << kConfigs << "/aliengo.yaml\n  arm: " << kConfigs
                      << "/arm.yaml\n  controller: " << kConfigs << "/controller.yaml\n  observer: " << kConfigs
                      << "/observer.yaml\n  gait: " << kConfigs
                      << "/gait_back_diagonal_crawl_df07.yaml\n  payload: 2.0\n  regime: cd\n  forward_speed: 0.1\n"
                      << "  duration: 60.0\n  timing: lockstep\n";
  return path;
}

struct GaitCounter {
  int n = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&) { ++n; }
};

// One `zimp session` started in the background on a URL of the test's own, so the test hears
// the bus and knows when the robot walks.
class RunningSession {
 public:
  explicit RunningSession(const std::string& name)
      : dir_(scratch_dir(name)),
        port_(LcmPortReservation::reserve()),
        lcm_(port_.url()),
        session_(Process::start({"zimp session", {ZIMP_BINARY, "session", "--scenario", walking_scenario(dir_), "--out",
                                                  dir_ + "/out", "--lcm-url", port_.url(), "--execution", "processes", "--json"},
                                 dir_ + "/stdout", dir_ + "/stderr"})) {
    lcm_.subscribe(channel::kGait, &GaitCounter::on, &gait_);
  }

  // Waits until the gait has changed contacts twice (the robot is walking) and the nodes run.
  void wait_until_walking() {
    const auto start = Clock::now();
    while (gait_.n < 2 && since(start) < 120 && session_.running()) lcm_.handleTimeout(50);
    ASSERT_GE(gait_.n, 2) << "the session never walked: " << slurp(dir_ + "/stderr");
    const nlohmann::json record = nlohmann::json::parse(slurp(dir_ + "/out/session.json"));
    for (const auto& p : record["processes"]) pids_[p["name"].get<std::string>()] = p["pid"].get<pid_t>();
    ASSERT_EQ(pids_.size(), 3u);
  }

  pid_t pid(const std::string& node) { return pids_.at(node); }
  std::vector<pid_t> node_pids() const { return {pids_.at("controller"), pids_.at("observer"), pids_.at("sim")}; }
  Process& session() { return session_; }
  std::string err() const { return slurp(dir_ + "/stderr"); }
  std::string log() const { return dir_ + "/out/session.lcmlog"; }

 private:
  std::string dir_;
  LcmPortReservation port_;
  lcm::LCM lcm_;
  GaitCounter gait_;
  Process session_;
  std::map<std::string, pid_t> pids_;
};

// The log a failed session leaves: every byte an intact event, states in it, its manifest
// written, and `zimp log verify` content with it.
void expect_intact_log(const std::string& log) {
  recorder::LogReader reader(log);
  std::size_t states = 0;
  while (const recorder::LogEvent* ev = reader.next()) states += ev->channel == channel::kAliengoState;
  EXPECT_GT(states, 1000u);
  EXPECT_EQ(reader.damaged_bytes(), 0u);
  const CommandResult verify = run_command(std::string(ZIMP_BINARY) + " log verify " + log);
  EXPECT_EQ(verify.exit_code, 0) << verify.out << verify.err;
}

// Sends `sig` to `node` once the robot walks; the session must end within `within` s, exit 1,
// say each of `says` on stderr, leave no node running and an intact log.
void expect_fault_ends_session(const std::string& name, const std::string& node, int sig, double within,
                               const std::vector<std::string>& says) {
  RunningSession s(name);
  ASSERT_NO_FATAL_FAILURE(s.wait_until_walking());
  ::kill(s.pid(node), sig);
  const auto sent = Clock::now();
  const std::optional<ExitStatus> st = s.session().wait_for(30);
  ASSERT_TRUE(st.has_value());
  EXPECT_LT(since(sent), within);
  EXPECT_EQ(st->shell_code(), 1);
  for (const std::string& text : says) EXPECT_NE(s.err().find(text), std::string::npos) << text << " in:\n" << s.err();
  EXPECT_TRUE(all_gone_within(s.node_pids(), 1.0));
  expect_intact_log(s.log());
}

TEST(SessionFaults, ControllerKilledMidWalkEndsTheSessionNamingIt) {
  expect_fault_ends_session("fault_controller_kill", "controller", SIGKILL, 3.0,
                            {"controller: killed by signal 9 (SIGKILL)", "last lines of"});
}

TEST(SessionFaults, HangingControllerIsNamedAndKilled) {
  // The default stall timeout is 5 s.
  expect_fault_ends_session("fault_controller_stop", "controller", SIGSTOP, 8.0,
                            {"controller: hung: no ALIENGO_COMMAND for", "(process stopped); killed"});
}

TEST(SessionFaults, SimKilledEndsTheSessionNamingIt) {
  expect_fault_ends_session("fault_sim_kill", "sim", SIGKILL, 3.0, {"sim: killed by signal 9 (SIGKILL)"});
}

TEST(SessionFaults, ObserverKilledMidWalkEndsTheSessionNamingIt) {
  expect_fault_ends_session("fault_observer_kill", "observer", SIGKILL, 3.0, {"observer: killed by signal 9 (SIGKILL)"});
}

// The controller waits for the stopped observer's wrench 1 s a tick, so the sim and the
// controller go on slowly and the observer is the one silent longest.
TEST(SessionFaults, HangingObserverIsNamedAndKilled) {
  expect_fault_ends_session("fault_observer_stop", "observer", SIGSTOP, 8.0,
                            {"observer: hung: no ZIMP_WRENCH for", "(process stopped); killed"});
}

TEST(SessionFaults, SessionKilledLeavesNoNodeRunning) {
  RunningSession s("fault_session_kill");
  ASSERT_NO_FATAL_FAILURE(s.wait_until_walking());
  std::vector<pid_t> children = children_of(s.session().pid());
  std::sort(children.begin(), children.end());
  std::vector<pid_t> nodes = s.node_pids();
  std::sort(nodes.begin(), nodes.end());
  ASSERT_EQ(children, nodes);  // pgrep -P finds exactly the three nodes
  s.session().signal(SIGKILL);
  s.session().wait();
  EXPECT_TRUE(all_gone_within(children, 2.0));
  // The log up to the kill: every complete event readable (its tail may be torn).
  recorder::LogReader reader(s.log());
  std::size_t events = 0;
  while (reader.next() != nullptr) ++events;
  EXPECT_GT(events, 1000u);
}

}  // namespace
}  // namespace zimp::test
