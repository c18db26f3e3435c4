// The promotion gate (deploy/README.md "Promotion"): `zimp live --dry-run` refuses a build and
// config without a passing record and names the promote command; after `zimp promote` passes
// (the stock controller, the golden suite and the promotion campaign, once) it passes; a config
// or a file it names changed by one byte is refused again; a failed promotion is recorded as
// failed and refused; a corrupt record is one clear line, exit 2. Plus the record's library.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "../cli/run_command.hpp"
#include "zimp/common/error.hpp"
#include "zimp/deploy/promotion.hpp"

namespace zimp::test {
namespace {
namespace fs = std::filesystem;

const std::string kSource = ZIMP_SOURCE_DIR;
const std::string kZimp = std::string(ZIMP_BINARY_DIR) + "/cli/zimp";
const std::string kController = std::string(ZIMP_BINARY_DIR) + "/controller/zimp-controller";
const std::string kBridge = std::string(ZIMP_BINARY_DIR) + "/deploy/zimp-bridge";

// datasets/configs copied to `dir`, so one byte of them can change.
std::string copy_configs(const std::string& dir) {
  fs::remove_all(dir);
  fs::copy(kSource + "/datasets/configs", dir, fs::copy_options::recursive);
  return dir;
}

void replace_in(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = slurp(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " in " << path;
  text.replace(at, from.size(), to);
  write_file(path, text);
}

std::string live(const std::string& config, const std::string& records, const std::string& more = "") {
  return kZimp + " live --dry-run --controller " + kController + " --config " + config + " --records " + records + " " + more;
}

std::string expected_promote(const std::string& config, const std::string& records) {
  return "run: zimp promote --controller " + kController + " --config " + fs::absolute(config).lexically_normal().string() +
         " --records " + records;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n' ? 1 : 0;
  return n;
}

TEST(Promotion, LiveRefusesUnpromotedThenPassesAfterPromoteAndRefusesAChangedByte) {
  const std::string dir = scratch_dir("promotion_gate");
  const std::string configs = copy_configs(dir + "/configs");
  const std::string config = configs + "/controller.yaml", records = dir + "/records";

  // Never promoted: refused, the one line saying which command to run.
  CommandResult r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("zimp live: refused: no promotion record"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected_promote(config, records)), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.out.find("FAIL  promotion"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok    controller_config"), std::string::npos) << r.out;
  // Without --dry-run the same refusal, and nothing starts.
  r = run_command(kZimp + " live --controller " + kController + " --config " + config + " --records " + records + " --out " + dir +
                  "/live_refused");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(expected_promote(config, records)), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/live_refused"));
  r = run_command(live(config, records, "--json"));
  EXPECT_EQ(r.exit_code, 1);
  nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_FALSE(doc["ok"].get<bool>());
  EXPECT_NE(doc["promote_command"].get<std::string>().find("zimp promote --controller " + kController), std::string::npos);

  // Promoted with the real suite and campaign (about 12 s on 2 cores).
  r = run_command(kZimp + " promote --controller " + kController + " --config " + config + " --records " + records + " --work " + dir +
                  "/work --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["passed"].get<bool>());
  ASSERT_EQ(doc["verdicts"].size(), 4u) << doc.dump(2);  // the suite, three campaign sessions
  EXPECT_EQ(doc["verdicts"][0]["name"], "replay_suite");
  EXPECT_EQ(doc["controller"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(doc["config"]["path"], fs::absolute(config).lexically_normal().string());
  bool names_robot = false;
  for (const auto& f : doc["config_files"]) names_robot = names_robot || f["path"] == configs + "/aliengo.yaml";
  EXPECT_TRUE(names_robot) << doc["config_files"].dump();
  EXPECT_GE(doc["datasets"].size(), 7u);  // six goldens and their scenarios, the campaign, its scenario
  const std::string record = doc["record"];
  ASSERT_TRUE(fs::exists(record));
  EXPECT_NE(r.err.find("[2/2] check campaign"), std::string::npos) << r.err;  // progress on stderr

  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok    promotion"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok    robot_link: --link sim"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok    clock"), std::string::npos) << r.out;
  r = run_command(live(config, records, "--json"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(r.out)["ok"].get<bool>());
  // The Unitree link: this build's bridge has no SDK, so the promoted build does not go live on
  // it, with or without --dry-run, and says how to build one; a bad link config is named first.
  r = run_command(live(config, records, "--link unitree"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("FAIL  robot_link: --link unitree: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("has no Unitree link (a build without the SDK: configure with -DZIMP_UNITREE_SDK_DIR"), std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("zimp live: refused: robot_link failed"), std::string::npos) << r.err;
  std::string link_config = slurp(configs + "/unitree_link.yaml");
  link_config.replace(link_config.find("contact_force_n:"), 16, "contact_force:");
  write_file(dir + "/unitree_link.yaml", link_config);
  r = run_command(live(config, records, "--link unitree --unitree-config " + dir + "/unitree_link.yaml"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("FAIL  robot_link: --link unitree: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unitree_link.contact_force: unknown key"), std::string::npos) << r.out;
  r = run_command(kZimp + " live --controller " + kController + " --config " + config + " --records " + records +
                  " --link unitree --out " + dir + "/live_unitree");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir + "/live_unitree"));

  // The live session itself, 3 s against the realtime sim through the bridge: every node
  // started, watched and ended with the scenario, one log.
  std::string scenario = slurp(kSource + "/datasets/configs/scenarios/walk_realtime_2p5kg_cd.yaml");
  for (std::size_t at; (at = scenario.find("../")) != std::string::npos;) scenario.replace(at, 3, configs + "/");
  write_file(dir + "/live_3s.yaml", scenario);
  replace_in(dir + "/live_3s.yaml", "duration: 60.0", "duration: 3.0");
  r = run_command(kZimp + " live --controller " + kController + " --config " + config + " --records " + records + " --scenario " + dir +
                  "/live_3s.yaml --out " + dir + "/live --json");
  doc = nlohmann::json::parse(r.out);
  const std::string failure = doc.value("failure", "");
  // The machine not keeping the 20 ms limits (a timing fault: the supervisor lays the robot down,
  // exit 1) says nothing of the gate; any other failure does.
  const bool timing_fault = failure.rfind("supervisor fault: stale_", 0) == 0 || failure.rfind("supervisor fault: loop_stall", 0) == 0;
  if (timing_fault) {
    EXPECT_EQ(r.exit_code, 1);
    std::cout << "note: the live session ended on a timing fault of this machine: " << failure << "\n";
  } else {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(failure, "") << doc.dump(2);
    EXPECT_EQ(doc["bridge"]["supervisor_mode"], "active") << doc.dump(2);
  }
  ASSERT_EQ(doc["processes"].size(), 3u);
  for (const auto& p : doc["processes"]) EXPECT_EQ(p["exit"], "exited with code 0") << p["name"];
  EXPECT_EQ(doc["processes"][0]["argv"][0], kController);
  EXPECT_EQ(doc["processes"][2]["name"], "bridge");
  r = run_command(kZimp + " log info " + dir + "/live/live.lcmlog --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ALIENGO_COMMAND"), std::string::npos);
  EXPECT_NE(r.out.find("ZIMP_WRENCH"), std::string::npos);
  // The live log replays: the controller with the promoted config (the scenario recorded first
  // gives the load), the bridge's ticks with its config; bit for bit, whatever the run ended on.
  r = run_command(kZimp + " replay " + dir + "/live/live.lcmlog --config " + config + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).value("identical", false)) << r.out;
  r = run_command(kBridge + " --config " + kSource + "/datasets/configs/bridge.yaml --replay " + dir + "/live/live.lcmlog --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).value("identical", false)) << r.out;

  // The Unitree link's wiring, with a stand-in bridge that says it has the link (no robot here):
  // zimp live starts it on the Unitree link for the scenario's duration with the link's config,
  // records a hardware session, and ends with the bridge.
  const std::string fake_bridge = dir + "/fake-bridge";
  write_file(fake_bridge, "#!/bin/sh\nfor a in \"$@\"; do [ \"$a\" = --describe-links ] && { echo '{\"links\": [\"sim\", "
                          "\"unitree\"], \"unitree_sdk\": true}'; exit 0; }; done\necho \"$@\" > " + dir +
                          "/fake-bridge.argv\necho '{\"end\": \"--stop-after reached, robot down\", \"stop\": \"--stop-after "
                          "reached\", \"supervisor_mode\": \"down\", \"fault\": \"\"}'\n");
  fs::permissions(fake_bridge, fs::perms::owner_all);
  r = run_command("ZIMP_BRIDGE_BIN=" + fake_bridge + " " + live(config, records, "--link unitree"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok    robot_link: --link unitree: " + fake_bridge + " has the Unitree link"), std::string::npos) << r.out;
  // A controller that needs ARM_STATE (the ARMPC) cannot go on the robot's bus, which has none.
  r = run_command("ZIMP_BRIDGE_BIN=" + fake_bridge + " " + live(configs + "/controller_armpc.yaml", records, "--link unitree"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("controller_armpc.yaml needs ARM_STATE"), std::string::npos) << r.out;
  r = run_command("ZIMP_BRIDGE_BIN=" + fake_bridge + " " + kZimp + " live --controller " + kController + " --config " + config +
                  " --records " + records + " --scenario " + dir + "/live_3s.yaml --link unitree --out " + dir + "/live_unitree --json");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto unitree_run = nlohmann::json::parse(r.out);
  ASSERT_EQ(unitree_run["processes"].size(), 2u) << unitree_run.dump(2);  // no ARM_STATE on the robot: no observer
  EXPECT_EQ(unitree_run["processes"][1]["name"], "bridge");
  const std::string argv = slurp(dir + "/fake-bridge.argv");
  EXPECT_NE(argv.find("--link unitree --unitree-config " + kSource + "/datasets/configs/unitree_link.yaml --stop-after 3 --json"), std::string::npos) << argv;
  EXPECT_EQ(argv.find("--scenario"), std::string::npos) << argv;
  const auto manifest = nlohmann::json::parse(slurp(dir + "/live_unitree/live.lcmlog.json"));
  EXPECT_NE(manifest.dump().find("\"source\":\"hardware\""), std::string::npos) << manifest.dump(2);

  // One byte of the config: another config, never promoted.
  const std::string original = slurp(config);
  replace_in(config, "max_reach: 0.2 ", "max_reach: 0.21 ");
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no promotion record"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected_promote(config, records)), std::string::npos) << r.err;
  write_file(config, original);

  // One byte of the robot file it names (a comment: it still loads).
  const std::string robot = configs + "/aliengo.yaml";
  const std::string robot_text = slurp(robot);
  write_file(robot, "#\n" + robot_text);
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("aliengo.yaml: changed since its promotion"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected_promote(config, records)), std::string::npos) << r.err;
  write_file(robot, robot_text);
  EXPECT_EQ(run_command(live(config, records)).exit_code, 0);

  // A corrupt record: one line naming it, exit 2, never a crash.
  const std::string good = slurp(record);
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {good.substr(0, good.size() / 2), "malformed JSON"},
           {"", "malformed JSON"},
           {"[1, 2]", "not a promotion record"}}) {
    write_file(record, text);
    r = run_command(live(config, records));
    EXPECT_EQ(r.exit_code, 2) << says << ": " << r.err;
    EXPECT_NE(r.err.find(record), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("corrupt promotion record"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  nlohmann::json edited = nlohmann::json::parse(good);
  edited.erase("verdicts");
  write_file(record, edited.dump());
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("verdicts: missing"), std::string::npos) << r.err;
  edited = nlohmann::json::parse(good);
  edited["verdicts"][1]["pass"] = false;  // says passed, shows a failure
  write_file(record, edited.dump());
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not every verdict passed"), std::string::npos) << r.err;
  edited = nlohmann::json::parse(good);
  edited["config"]["sha256"] = std::string(64, '0');
  write_file(record, edited.dump());
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("its hashes are not the ones its name says"), std::string::npos) << r.err;
}

// A failing check: the record is written, marked failed, exit 1, and live refuses it. Swing kp
// 60 -> 61 diverges from the walk golden (replay/README.md); one golden and one short session.
TEST(Promotion, AFailedPromotionIsRecordedAndRefused) {
  const std::string dir = scratch_dir("promotion_failed");
  const std::string configs = copy_configs(dir + "/configs");
  const std::string config = configs + "/controller.yaml", records = dir + "/records";
  replace_in(config, "kp: [60, 60, 60]", "kp: [61, 60, 60]");
  fs::create_directories(dir + "/suite");
  fs::copy(kSource + "/datasets/sessions/walk.lcmlog.zst", dir + "/suite/walk.lcmlog.zst");
  CommandResult r = run_command(kZimp + " promote --controller " + kController + " --config " + config + " --records " + records +
                                " --suite " + dir + "/suite --campaign " + kSource + "/tests/deploy/promotion_short.yaml --work " +
                                dir + "/work");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("FAIL  replay_suite: 1 of 2 replays bit for bit; differ: walk.lcmlog.zst zimp-controller at ALIENGO_COMMAND.kp[3] seq 750"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("PASS  campaign/regime-cd"), std::string::npos) << r.out;  // the campaign runs all the same
  EXPECT_NE(r.out.find("not promoted"), std::string::npos) << r.out;
  ASSERT_EQ(fs::directory_iterator(records) != fs::directory_iterator(), true);
  const std::string record = fs::directory_iterator(records)->path().string();
  const nlohmann::json doc = nlohmann::json::parse(slurp(record));
  EXPECT_FALSE(doc["passed"].get<bool>());
  r = run_command(live(config, records));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("failed (replay_suite"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected_promote(config, records)), std::string::npos) << r.err;
}

TEST(Promotion, BadInputIsExit2AndWritesNoRecord) {
  const std::string dir = scratch_dir("promotion_bad");
  const std::string configs = copy_configs(dir + "/configs");
  const std::string records = dir + "/records";
  replace_in(configs + "/controller.yaml", "max_reach:", "max_rech:");
  struct Case {
    std::string args, says;
  };
  for (const Case& c : std::vector<Case>{
           {"--controller " + dir + "/nope --config " + configs + "/controller.yaml", "nope: not an executable file"},
           {"--controller " + kController + " --config " + dir + "/nope.yaml", "nope.yaml: cannot read"},
           {"--controller " + kController + " --config " + configs + "/controller.yaml", "max_rech"},
           {"--controller " + kController + " --config " + kSource + "/datasets/configs/controller.yaml --suite " + dir,
            "no *.lcmlog"},
       }) {
    const CommandResult r = run_command(kZimp + " promote " + c.args + " --records " + records);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(records));
  const CommandResult r = run_command(kZimp + " live --dry-run --controller " + dir + "/nope --records " + records);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope: not an executable file"), std::string::npos) << r.err;
}

TEST(PromotionRecord, NamedFilesRoundTripAndMatching) {
  const std::string dir = scratch_dir("promotion_record");
  const std::string configs = copy_configs(dir + "/configs");
  const std::vector<deploy::FileHash> named = deploy::files_named_by(configs + "/controller.yaml");
  std::vector<std::string> names;
  for (const auto& f : named) names.push_back(fs::path(f.path).filename().string());
  // The robot, gait and arm files the controller config names.
  EXPECT_EQ(names, (std::vector<std::string>{"aliengo.yaml", "arm.yaml", "gait_back_diagonal_crawl_df08.yaml"}));

  deploy::PromotionRecord rec;
  rec.subject = deploy::hash_subject(kController, configs + "/controller.yaml");
  rec.verdicts = {{"replay_suite", true, "12 of 12"}};
  rec.passed = true;
  rec.created_utc = "2026-12-16T21:40:00Z";
  const deploy::PromotionRecord back = deploy::record_from_json(rec.to_json(), "test");
  EXPECT_EQ(back.to_json(), rec.to_json());
  deploy::write_record(dir + "/records", rec);
  EXPECT_EQ(deploy::match_record(dir + "/records", rec.subject).status, deploy::MatchStatus::Passed);
  deploy::PromotionSubject other = rec.subject;
  other.config.sha256[0] = other.config.sha256[0] == 'a' ? 'b' : 'a';
  EXPECT_EQ(deploy::match_record(dir + "/records", other).status, deploy::MatchStatus::NoRecord);
  other = rec.subject;
  other.config_files.pop_back();
  EXPECT_EQ(deploy::match_record(dir + "/records", other).status, deploy::MatchStatus::FilesChanged);
  EXPECT_THROW(deploy::record_from_json(nlohmann::json{{"format", "zimp-promotion-record"}, {"version", 1}}, "t"), InputError);
}

}  // namespace
}  // namespace zimp::test
