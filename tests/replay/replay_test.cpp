// `zimp replay` as a user runs it: the golden sessions replay bit for bit through zimp-controller
// (three times in a row, and from two processes at once), a changed gain diverges at the first
// command it changes, naming the field, `--update` rewrites a golden, and bad input is one line
// and exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <regex>
#include <thread>
#include <cmath>
#include <chrono>
#include <set>

#include "../cli/run_command.hpp"
#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/plan_t.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"
#include <lcm/lcm-cpp.hpp>
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_writer.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::test {
namespace {

namespace fs = std::filesystem;
const std::string kZimp = ZIMP_BINARY;
const std::string kSource = ZIMP_SOURCE_DIR;
const std::string kGoldens = kSource + "/datasets/sessions";
const std::string kWalk = kGoldens + "/walk.lcmlog.zst";

nlohmann::json json_of(const CommandResult& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not JSON: " << r.out << "\nstderr: " << r.err;
    return {};
  }
}

// `zimp replay ARGS --json` that is to find a difference: exit 1, not identical; its document.
nlohmann::json diverging_replay(const std::string& args) {
  const CommandResult r = run_command(kZimp + " replay " + args + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json j = json_of(r);
  EXPECT_FALSE(j.value("identical", true));
  EXPECT_TRUE(j["first_divergence"].is_object()) << r.out;
  return j;
}

void expect_suite_identical(const nlohmann::json& j) {
  EXPECT_TRUE(j.value("identical", false));
  ASSERT_TRUE(j.contains("sessions"));
  // standing, walk, impulse, sinusoid, rough, realtime walk: each through the controller and the observer
  EXPECT_EQ(j["sessions"].size(), 12u);
  std::map<std::string, int> per_node;
  for (const auto& s : j["sessions"]) ++per_node[s["node"].get<std::string>()];
  EXPECT_EQ(per_node["zimp-controller"], 6);
  EXPECT_EQ(per_node["zimp-observer"], 6);
  for (const auto& s : j["sessions"]) {
    EXPECT_TRUE(s["identical"].get<bool>()) << s.dump();
    EXPECT_EQ(s["differences"].get<int>(), 0) << s["log"];
    EXPECT_GE(s["compared"].get<int>(), 1500) << s["log"];  // every command of 3-4 s at 500 Hz, and plans
    EXPECT_TRUE(s["first_divergence"].is_null());
    EXPECT_NE(s["recorded_build"].get<std::string>(), "unknown") << s["log"];  // the session event names it
    EXPECT_FALSE(s["replay_build"].get<std::string>().empty());
  }
}

// A copy of the stock controller config with one line replaced, its relative paths made absolute.
std::string controller_config_with(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = slurp(kSource + "/datasets/configs/controller.yaml");
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  };
  replace("robot_config: aliengo.yaml", "robot_config: " + kSource + "/datasets/configs/aliengo.yaml");
  replace("gait_config: gait_", "gait_config: " + kSource + "/datasets/configs/gait_");
  replace("arm_config: arm.yaml", "arm_config: " + kSource + "/datasets/configs/arm.yaml");
  if (!from.empty()) replace(from, to);
  const std::string path = dir + "/controller.yaml";
  write_file(path, text);
  return path;
}

TEST(ReplayGoldens, EverySessionReplaysBitExactlyThreeTimesInARow) {
  for (int i = 0; i < 3; ++i) {
    const CommandResult r = run_command(kZimp + " replay --suite " + kGoldens + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    expect_suite_identical(json_of(r));
  }
}

// The live goldens (the same recorded inputs, the outputs of the live config, the MPC two ticks
// beside the loop): what `zimp promote` replays a live config against by default. With the stock
// config instead they differ (each plan comes two ticks later), so a promotion against the wrong
// suite fails rather than passes.
TEST(ReplayGoldens, TheLiveSuiteReplaysBitExactlyWithTheLiveConfigOnly) {
  const std::string live_suite = std::string(ZIMP_SOURCE_DIR) + "/datasets/sessions_live";
  const std::string configs = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";
  CommandResult r = run_command(kZimp + " replay --suite " + live_suite + " --config " + configs + "/controller_live.yaml --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_suite_identical(json_of(r));
  r = run_command(kZimp + " replay --suite " + live_suite + " --config " + configs + "/controller.yaml --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
}

TEST(ReplayGoldens, TwoProcessesAtOnceBothReplayBitExactly) {
  const std::string dir = scratch_dir("replay_parallel");
  std::vector<Process> ps;
  for (int i = 0; i < 2; ++i) {
    const std::string stem = dir + "/run" + std::to_string(i);
    ps.push_back(Process::start({"replay", {kZimp, "replay", "--suite", kGoldens, "--json"}, stem + ".out", stem + ".err"}));
  }
  for (int i = 0; i < 2; ++i) {
    const std::string stem = dir + "/run" + std::to_string(i);
    EXPECT_TRUE(ps[static_cast<std::size_t>(i)].wait().ok()) << slurp(stem + ".err");
    CommandResult r;
    r.out = slurp(stem + ".out");
    expect_suite_identical(json_of(r));
  }
}

// The swing kp is used from the first lift-off on: the first command with a leg at 60 (the swing
// kp; stand is 250, stance 0) is the first the change reaches, and nothing before it differs.
TEST(ReplayConfig, ChangedGainDivergesAtTheFirstCommandItChangesNamingTheField) {
  std::int64_t first_swing_seq = -1;
  recorder::LogReader reader(kWalk);
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel != channel::kAliengoCommand) continue;
    aliengo_command_t c;
    ASSERT_TRUE(safe_decode(ev->data, ev->size, c));
    if (std::find(std::begin(c.kp), std::end(c.kp), 60.0) != std::end(c.kp)) {
      first_swing_seq = c.seq;
      break;
    }
  }
  ASSERT_GT(first_swing_seq, 0);
  const std::string dir = scratch_dir("replay_gain");
  const std::string changed = controller_config_with(dir, "    kp: [60, 60, 60]", "    kp: [61, 60, 60]");
  const nlohmann::json j = diverging_replay(kWalk + " --config " + changed);
  ASSERT_TRUE(j["first_divergence"].is_object());
  const auto& d = j["first_divergence"];
  EXPECT_EQ(d["channel"], "ALIENGO_COMMAND");
  EXPECT_EQ(d["seq"].get<std::int64_t>(), first_swing_seq);
  EXPECT_TRUE(std::regex_match(d["field"].get<std::string>(), std::regex(R"(kp\[(0|3|6|9)\])"))) << d.dump();
  EXPECT_EQ(d["recorded"].get<double>(), 60.0);
  EXPECT_EQ(d["replayed"].get<double>(), 61.0);
  ASSERT_EQ(j["fields"].size(), 1u) << j["fields"].dump();  // open loop: the states are the recorded ones
  EXPECT_EQ(j["fields"][0]["field"], "ALIENGO_COMMAND.kp");
  EXPECT_DOUBLE_EQ(j["fields"][0]["max_abs"].get<double>(), 1.0);

  // The same config unchanged replays identically (the copy itself changes nothing).
  const std::string same = controller_config_with(scratch_dir("replay_gain_same"), "", "");
  const CommandResult s = run_command(kZimp + " replay " + kWalk + " --config " + same);
  EXPECT_EQ(s.exit_code, 0) << s.out << s.err;
  // A tolerance that covers the change, or ignoring the field, makes it pass.
  EXPECT_EQ(run_command(kZimp + " replay " + kWalk + " --config " + changed + " --tolerance kp=1").exit_code, 0);
  EXPECT_EQ(run_command(kZimp + " replay " + kWalk + " --config " + changed + " --ignore ALIENGO_COMMAND.kp").exit_code, 0);
  EXPECT_EQ(run_command(kZimp + " replay " + kWalk + " --config " + changed + " --tolerance kp=0.5").exit_code, 1);
  // --report: the page names the first divergence and draws the field around it.
  EXPECT_EQ(run_command(kZimp + " replay " + kWalk + " --config " + changed + " --report " + dir + "/report").exit_code, 1);
  const std::string page = slurp(dir + "/report/index.html");
  EXPECT_NE(page.find("ALIENGO_COMMAND seq " + std::to_string(first_swing_seq)), std::string::npos) << page;
  EXPECT_NE(page.find("<b>" + d["field"].get<std::string>() + "</b>"), std::string::npos) << page;
  const std::string csv = slurp(dir + "/report/ALIENGO_COMMAND_" + d["field"].get<std::string>().replace(2, 1, "_").replace(4, 1, "_") + ".csv");
  EXPECT_NE(csv.find("61"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir + "/report/ALIENGO_COMMAND_" + d["field"].get<std::string>().replace(2, 1, "_").replace(4, 1, "_") + ".png"));
}

// A copy of the stock observer config with one line replaced, its arm path made absolute.
std::string observer_config_with(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = slurp(kSource + "/datasets/configs/observer.yaml");
  const std::string arm = "arm_config: arm.yaml";
  text.replace(text.find(arm), arm.size(), "arm_config: " + kSource + "/datasets/configs/arm.yaml");
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const std::string path = dir + "/observer.yaml";
  write_file(path, text);
  return path;
}

// zimp-observer replays through the same code as the controller (only what --describe-io
// declares): the walk golden bit for bit, and a changed gain diverges at the first wrench the
// gain enters (seq 1: seq 0 starts the momentum integral with a zero residual), in the force and
// the residual only.
TEST(ReplayObserver, ReplaysBitExactlyAndAChangedGainDivergesAtTheFirstWrenchItChanges) {
  const CommandResult same = run_command(kZimp + " replay " + kWalk + " --node zimp-observer --json");
  EXPECT_EQ(same.exit_code, 0) << same.err;
  const nlohmann::json s = json_of(same);
  EXPECT_TRUE(s.value("identical", false)) << same.out;
  EXPECT_EQ(s["node"], "zimp-observer");
  EXPECT_EQ(s["compared"].get<int>(), 2001);  // one ZIMP_WRENCH a state over 4 s
  const std::string copy = observer_config_with(scratch_dir("replay_observer_same"), "", "");
  EXPECT_EQ(run_command(kZimp + " replay " + kWalk + " --node zimp-observer --config " + copy).exit_code, 0);

  const std::string changed = observer_config_with(scratch_dir("replay_observer_gain"), "gain: 40.0", "gain: 41.0");
  const nlohmann::json j = diverging_replay(kWalk + " --node zimp-observer --config " + changed);
  ASSERT_TRUE(j["first_divergence"].is_object());
  const auto& d = j["first_divergence"];
  EXPECT_EQ(d["channel"], "ZIMP_WRENCH");
  EXPECT_EQ(d["seq"].get<std::int64_t>(), 1);
  EXPECT_TRUE(std::regex_match(d["field"].get<std::string>(), std::regex(R"((force|residual)\[[0-2]\])"))) << d.dump();
  std::set<std::string> fields;
  for (const auto& f : j["fields"]) fields.insert(f["field"].get<std::string>());
  EXPECT_EQ(fields, (std::set<std::string>{"ZIMP_WRENCH.force", "ZIMP_WRENCH.residual"})) << j["fields"].dump();
  EXPECT_GE(j["differences"].get<int>(), 1900);  // every wrench after the first
}

// A live observer that refuses ticks (a non-finite arm state, then arm states that stop coming)
// answers them with observer_reset events and no wrench; its log replays bit for bit: the steps
// without a wrench are fed as well, with the arm state each event names.
struct LiveOutputs {
  recorder::LogWriter* writer = nullptr;
  int wrenches = 0, events = 0;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    writer->write(next_utime, channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
    (channel == channel::kWrench ? wrenches : events)++;
  }
  std::int64_t next_utime = 0;
};

TEST(ReplayObserver, RefusedTicksOfALiveObserverReplayBitExactly) {
  const std::string dir = scratch_dir("replay_observer_refusals");
  const std::string log = dir + "/live.lcmlog";
  // An arm state 4 ms old is used, 6 ms old is not (stale_after_s between the two).
  const std::string config = observer_config_with(dir, "stale_after_s: 0.004", "stale_after_s: 0.005");
  LcmPortReservation port = LcmPortReservation::reserve();
  lcm::LCM lcm{port.url()};
  recorder::LogWriter writer(log);
  LiveOutputs out;
  out.writer = &writer;
  lcm.subscribe(channel::kWrench, &LiveOutputs::on, &out);
  lcm.subscribe(channel::kEvent, &LiveOutputs::on, &out);
  Process node = Process::start({"observer", {ZIMP_OBSERVER, "--config", config, "--lcm-url", port.url()}, dir + "/obs.out", dir + "/obs.err"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the node subscribe
  auto publish = [&](const char* channel, const auto& msg) {
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    writer.write(msg.utime, channel, buf.data(), buf.size());
    lcm.publish(channel, &msg);
  };
  constexpr int kTicks = 40;
  for (int k = 0; k < kTicks; ++k) {
    const std::int64_t utime = 2000 * k;
    if (k < 25 || k > 28) {  // ticks 25-28: no arm state (tick 24's, stale from tick 27 on)
      arm_state_t arm{};
      arm.utime = utime;
      arm.seq = k;
      arm.q[1] = -0.4 + 0.01 * std::sin(0.3 * k);
      arm.q[2] = 1.0;
      arm.dq[1] = 0.003 * std::cos(0.3 * k);
      if (k == 10) arm.q[0] = std::nan("");  // tick 10: refused
      publish(channel::kArmState, arm);
    }
    aliengo_state_t s{};
    s.utime = utime;
    s.seq = 100 + k;
    s.base_orientation[0] = 1;
    s.imu_accel[2] = 9.81;
    out.next_utime = utime;
    const int before = out.wrenches + out.events;
    publish(channel::kAliengoState, s);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
    while (out.wrenches + out.events == before && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(20);
  }
  node.signal(SIGTERM);
  EXPECT_TRUE(node.wait().ok());
  writer.close();
  EXPECT_EQ(out.events, 2);  // tick 10, and tick 27 (the first with a stale arm)
  EXPECT_EQ(out.wrenches, kTicks - 3);  // none at 10, 27 and 28 (started again at 11 and 29)
  const CommandResult r = run_command(kZimp + " replay " + log + " --node zimp-observer --config " + config + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = json_of(r);
  EXPECT_TRUE(j.value("identical", false)) << r.out;
  EXPECT_EQ(j["compared"].get<int>(), out.wrenches + out.events);
}

// The deadline decision is data: a recorded solve time over safety.solve_deadline_s (0.02 s) in one
// ZIMP_PLAN of the walk makes the replayed controller hold at the next tick, the machine's own
// timing of the replayed solve notwithstanding (it takes ~1 ms).
TEST(ReplayTiming, TheLateSolveDecisionComesFromTheRecordedSolveTime) {
  const std::string dir = scratch_dir("replay_late");
  const std::string late = dir + "/late.lcmlog";
  std::int64_t plan_utime = -1, next_command_seq = -1;
  {
    recorder::LogReader reader(kWalk);
    recorder::LogWriter writer(late);
    int plans = 0;
    while (const recorder::LogEvent* ev = reader.next()) {
      std::string bytes(reinterpret_cast<const char*>(ev->data), ev->size);
      if (ev->channel == channel::kPlan && ++plans == 40) {
        plan_t p;
        ASSERT_TRUE(safe_decode(ev->data, ev->size, p));
        EXPECT_LT(p.solve_time_s, 0.02);
        p.solve_time_s = 0.05;
        plan_utime = p.utime;
        bytes.assign(static_cast<std::size_t>(p.getEncodedSize()), '\0');
        p.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      }
      if (ev->channel == channel::kAliengoCommand && plan_utime >= 0 && next_command_seq < 0) {
        aliengo_command_t c;
        ASSERT_TRUE(safe_decode(ev->data, ev->size, c));
        if (c.utime > plan_utime) next_command_seq = c.seq;
      }
      writer.write(ev->timestamp_us, ev->channel, bytes.data(), bytes.size());
    }
    writer.close();
  }
  ASSERT_GT(next_command_seq, 0);
  const CommandResult r = run_command(kZimp + " replay " + late + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json j = json_of(r);
  ASSERT_TRUE(j["first_divergence"].is_object()) << r.out;
  EXPECT_EQ(j["first_divergence"]["channel"], "ALIENGO_COMMAND");
  EXPECT_EQ(j["first_divergence"]["seq"].get<std::int64_t>(), next_command_seq);
  EXPECT_EQ(j["first_divergence"]["field"], "mode");
  EXPECT_EQ(j["first_divergence"]["recorded"].get<int>(), int{aliengo_command_t::MODE_WALK});
  EXPECT_EQ(j["first_divergence"]["replayed"].get<int>(), int{aliengo_command_t::MODE_HOLD});
}

// mpc.apply_after_ticks 2: the solve runs on the controller's own thread beside the ticks and its
// plan is applied two ticks after the state it was asked for, both in lockstep (in process) and
// in realtime (the node binaries, the wall clock: the live path); either log replays bit for bit
// through the node binary, and every plan is first used by the command two states later.
TEST(ReplayBesideTheTicks, APlanSolvedBesideTheTicksIsAppliedTwoTicksLaterAndReplaysBitExactly) {
  const std::string dir = scratch_dir("replay_beside");
  const std::string config = controller_config_with(dir, "apply_after_ticks: 0 ", "apply_after_ticks: 2 ");
  for (const std::string timing : {"lockstep", "realtime"}) {
    SCOPED_TRACE(timing);
    std::string scenario = slurp(kSource + "/datasets/sessions/scenarios/walk.yaml");
    for (std::size_t at; (at = scenario.find("../../")) != std::string::npos;) scenario.replace(at, 6, kSource + "/datasets/");
    scenario.replace(scenario.find(kSource + "/datasets/configs/controller.yaml"), (kSource + "/datasets/configs/controller.yaml").size(), config);
    scenario.replace(scenario.find("duration: 4.0"), 13, "duration: 3.0");
    scenario.replace(scenario.find("timing: lockstep"), 16, "timing: " + timing);
    write_file(dir + "/" + timing + ".yaml", scenario);
    const std::string out = dir + "/" + timing;
    const CommandResult s = run_command(kZimp + " session --scenario " + dir + "/" + timing + ".yaml --out " + out + " --json");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_FALSE(json_of(s).value("fell", true));
    const std::string log = out + "/session.lcmlog";

    std::map<std::int64_t, std::int64_t> asked_at;  // plan seq -> the state seq it names
    std::set<std::int64_t> used;
    int plans = 0, checked = 0;
    recorder::LogReader reader(log);
    while (const recorder::LogEvent* ev = reader.next()) {
      if (ev->channel == channel::kPlan) {
        plan_t p;
        ASSERT_TRUE(safe_decode(ev->data, ev->size, p));
        ASSERT_FALSE(p.inputs.empty());
        EXPECT_EQ(p.inputs[0].channel, channel::kAliengoState);
        asked_at[p.seq] = p.inputs[0].seq;
        ++plans;
      } else if (ev->channel == channel::kAliengoCommand) {
        aliengo_command_t c;
        ASSERT_TRUE(safe_decode(ev->data, ev->size, c));
        std::int64_t state_seq = -1, plan_seq = -1;
        for (const input_ref_t& r : c.inputs) {
          if (r.channel == channel::kAliengoState) state_seq = r.seq;
          if (r.channel == channel::kPlan) plan_seq = r.seq;
        }
        if (plan_seq >= 0 && used.insert(plan_seq).second) {
          ASSERT_TRUE(asked_at.count(plan_seq)) << "a command names plan " << plan_seq << " before it was published";
          EXPECT_EQ(state_seq, asked_at[plan_seq] + 2) << "plan " << plan_seq;
          ++checked;
        }
      }
    }
    EXPECT_GT(plans, 100);
    EXPECT_GT(checked, 100);
    for (int run = 0; run < 2; ++run) {
      const CommandResult r = run_command(kZimp + " replay " + log + " --json");
      EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
      EXPECT_TRUE(json_of(r).value("identical", false)) << r.out;
    }
  }
}

// A scenario without `gait:` stands on the gait its controller config names: the session records
// that file too (every file a recorded config names, in turn), so the log replays and
// resimulates without anything given.
TEST(ReplayRecordedConfigs, AScenarioWithoutAGaitReplaysAndResimulates) {
  const std::string dir = scratch_dir("replay_no_gait");
  const std::string c = kSource + "/datasets/configs/";
  write_file(dir + "/stand.yaml", "scenario:\n  name: stand_no_gait\n  robot: " + c + "aliengo.yaml\n  arm: " + c +
                                      "arm.yaml\n  payload: 2.5\n  regime: cd\n  controller: " + c +
                                      "controller.yaml\n  observer: " + c +
                                      "observer.yaml\n  terrain: {type: flat}\n  duration: 1.0\n  timing: lockstep\n");
  const CommandResult s = run_command(kZimp + " session --scenario " + dir + "/stand.yaml --out " + dir + "/run");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::string log = dir + "/run/session.lcmlog";
  const CommandResult r = run_command(kZimp + " replay " + log + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(json_of(r).value("identical", false)) << r.out;
  const CommandResult resim = run_command(kZimp + " replay --resim " + log + " --json");
  EXPECT_EQ(resim.exit_code, 0) << resim.err;
  EXPECT_TRUE(json_of(resim).value("identical", false)) << resim.out;
}

// `--suite --update` rewrites a golden's outputs (here with a changed gain standing in for a
// changed controller): afterwards the suite passes with the change and fails without it.
TEST(ReplaySuite, UpdateRewritesTheOutputsAndSaysWhatChanged) {
  const std::string dir = scratch_dir("replay_update");
  fs::create_directories(dir + "/suite");
  fs::copy_file(kWalk, dir + "/suite/walk.lcmlog.zst");
  const std::string changed = controller_config_with(dir, "    kp: [60, 60, 60]", "    kp: [61, 60, 60]");
  const CommandResult u = run_command(kZimp + " replay --suite " + dir + "/suite --update --config " + changed);
  EXPECT_EQ(u.exit_code, 0) << u.err;
  EXPECT_NE(u.out.find("updated: "), std::string::npos) << u.out;
  EXPECT_NE(u.out.find("first divergence"), std::string::npos) << u.out;
  EXPECT_NE(u.out.find("ALIENGO_COMMAND.kp"), std::string::npos) << u.out;
  EXPECT_EQ(run_command(kZimp + " replay --suite " + dir + "/suite --config " + changed).exit_code, 0);
  const CommandResult stock = run_command(kZimp + " replay --suite " + dir + "/suite");
  EXPECT_EQ(stock.exit_code, 1) << stock.out;
  EXPECT_NE(stock.out.find("kp["), std::string::npos) << stock.out;
}

// --resim reruns the golden's scenario from its recorded configs: this build reproduces the
// verdicts exactly; a smaller ZMP margin in the MPC changes them, and the report says which.
TEST(ReplayResim, SameBuildSameVerdictsAndAConfigChangeChangesThem) {
  const CommandResult same = run_command(kZimp + " replay --resim " + kWalk + " --json");
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  const nlohmann::json a = json_of(same);
  EXPECT_TRUE(a.value("identical", false));
  ASSERT_GE(a["verdicts"].size(), 10u);
  for (const auto& v : a["verdicts"]) EXPECT_FALSE(v["changed"].get<bool>()) << v.dump();

  const std::string dir = scratch_dir("replay_resim");
  const std::string margin = controller_config_with(dir, "    zmp_margin: 0.04 ", "    zmp_margin: 0.02 ");
  const CommandResult changed = run_command(kZimp + " replay --resim " + kWalk + " --config " + margin + " --json");
  EXPECT_EQ(changed.exit_code, 1) << changed.out << changed.err;
  const nlohmann::json b = json_of(changed);
  EXPECT_FALSE(b.value("identical", true));
  // replay/README.md: min_margin_m 0.046 -> 0.041 m (the violation share stays 0.0 %).
  bool margin_changed = false;
  for (const auto& v : b["verdicts"]) {
    if (v["name"] == "min_margin_m") {
      margin_changed = v["changed"].get<bool>();
      EXPECT_NEAR(v["recorded"].get<double>(), 0.046, 0.0005);
      EXPECT_NEAR(v["resimulated"].get<double>(), 0.041, 0.0005);
    }
  }
  EXPECT_TRUE(margin_changed) << b.dump();
}

// --play republishes the log on LCM in utime order, paced: the stand golden's 3 s at 10x take at
// least 0.3 s (a lower bound only: a loaded machine may take longer), the states arrive in order,
// and --channels selects.
TEST(ReplayPlay, RepublishesTheSelectedChannelsPacedByUtime) {
  const LcmPortReservation port = LcmPortReservation::reserve();
  lcm::LCM lcm(port.url());
  ASSERT_TRUE(lcm.good());
  std::vector<std::int64_t> seqs;
  long others = 0;
  struct Counter {
    std::vector<std::int64_t>* seqs;
    long* others;
    void on(const lcm::ReceiveBuffer* rb, const std::string& channel) {
      if (channel != channel::kAliengoState) {
        ++*others;
        return;
      }
      aliengo_state_t s;
      if (safe_decode(rb->data, rb->data_size, s)) seqs->push_back(s.seq);
    }
  } counter{&seqs, &others};
  lcm.subscribe(".*", &Counter::on, &counter);
  const std::string dir = scratch_dir("replay_play");
  Process p = Process::start({"play",
                              {kZimp, "replay", "--play", kGoldens + "/stand.lcmlog.zst", "--speed", "10", "--channels",
                               "ALIENGO_STATE", "--lcm-url", port.url(), "--json"},
                              dir + "/out", dir + "/err"});
  while (p.running()) lcm.handleTimeout(20);
  while (lcm.handleTimeout(200) > 0) {
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/out"));
  EXPECT_EQ(j["published"].get<long>(), 1501) << slurp(dir + "/err");
  EXPECT_GE(j["wall_time_s"].get<double>(), 0.29);
  EXPECT_EQ(others, 0);
  // UDP multicast may drop a packet on a loaded machine (seen: 1 to 29 of 1501 at 5 kHz): the
  // player's own count is exact, what arrives is in order and nearly all of it.
  ASSERT_FALSE(seqs.empty());
  EXPECT_GE(seqs.size(), 1400u);
  for (std::size_t i = 1; i < seqs.size(); ++i) EXPECT_GT(seqs[i], seqs[i - 1]);
}

// One line on stderr, exit 2.
void expect_bad_input(const CommandResult& r, const std::string& says) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ReplayBadInput, UnknownNode) {
  expect_bad_input(run_command(kZimp + " replay " + kWalk + " --node zimp-nope"), "unknown node 'zimp-nope'");
}

TEST(ReplayBadInput, LogWithoutTheNodesInputsNamesTheChannel) {
  const std::string dir = scratch_dir("replay_no_inputs");
  ASSERT_EQ(run_command(kZimp + " log filter " + kWalk + " " + dir + "/no_state.lcmlog --channels ALIENGO_STATE --invert").exit_code, 0);
  expect_bad_input(run_command(kZimp + " replay " + dir + "/no_state.lcmlog"), "no ALIENGO_STATE");
  ASSERT_EQ(run_command(kZimp + " log filter " + kWalk + " " + dir + "/no_command.lcmlog --channels ALIENGO_COMMAND --invert").exit_code, 0);
  expect_bad_input(run_command(kZimp + " replay " + dir + "/no_command.lcmlog"), "no ALIENGO_COMMAND");
}

// The plain log of the walk golden, and where each event starts.
std::string plain_walk(const std::string& dir, std::vector<std::uint64_t>* starts = nullptr) {
  const std::string plain = dir + "/walk.lcmlog";
  EXPECT_EQ(run_command("zstd -q -d -f " + kWalk + " -o " + plain).exit_code, 0);
  if (starts != nullptr) {
    recorder::LogReader reader(plain);
    while (const recorder::LogEvent* ev = reader.next()) starts->push_back(ev->offset);
  }
  return plain;
}

TEST(ReplayBadInput, AnotherSchemaVersionNamesTheType) {
  const std::string dir = scratch_dir("replay_schema");
  const std::string plain = plain_walk(dir);
  std::string bytes = slurp(plain);
  recorder::LogReader reader(plain);
  std::vector<std::uint64_t> state_data;
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel == channel::kAliengoState) state_data.push_back(ev->offset + 28 + ev->channel.size());
  }
  ASSERT_FALSE(state_data.empty());
  for (std::uint64_t at : state_data) bytes[at] = static_cast<char>(bytes[at] ^ 0x55);  // the type hash's first byte
  write_file(dir + "/schema.lcmlog", bytes);
  expect_bad_input(run_command(kZimp + " replay " + dir + "/schema.lcmlog"), "zimp.aliengo_state_t");
}

TEST(ReplayBadInput, TruncatedOrDamagedLogReplaysUpToTheDamageAndSaysWhere) {
  const std::string dir = scratch_dir("replay_damage");
  std::vector<std::uint64_t> starts;
  const std::string plain = plain_walk(dir, &starts);
  const std::string bytes = slurp(plain);
  // Truncated in the middle of an event.
  write_file(dir + "/truncated.lcmlog", bytes.substr(0, bytes.size() / 2));
  CommandResult r = run_command(kZimp + " replay " + dir + "/truncated.lcmlog --json");
  expect_bad_input(r, "damaged at byte");
  nlohmann::json j = json_of(r);
  EXPECT_TRUE(j.value("identical", false));
  EXPECT_GT(j.value("steps", 0), 500);
  EXPECT_LT(j.value("steps", 0), 1800);
  // A header overwritten in the middle: the replay stops there, the events after it unread.
  std::string damaged = bytes;
  const std::uint64_t at = starts[starts.size() / 3];
  for (int i = 0; i < 16; ++i) damaged[at + static_cast<std::uint64_t>(i)] = '\x7f';
  write_file(dir + "/damaged.lcmlog", damaged);
  r = run_command(kZimp + " replay " + dir + "/damaged.lcmlog --json");
  expect_bad_input(r, "damaged at byte " + std::to_string(at));
  j = json_of(r);
  EXPECT_TRUE(j.value("identical", false));
  EXPECT_GT(j.value("steps", 0), 300);
  EXPECT_LT(j.value("steps", 0), 1000);
}

TEST(ReplayBadInput, BadConfigIsTheControllersLine) {
  const std::string dir = scratch_dir("replay_bad_config");
  const std::string bad = controller_config_with(dir, "    kp: [60, 60, 60]", "    kpp: [60, 60, 60]");
  expect_bad_input(run_command(kZimp + " replay " + kWalk + " --config " + bad), "kpp");
}

}  // namespace
}  // namespace zimp::test
