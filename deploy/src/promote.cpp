// `zimp promote`: the golden suite and the check campaign through one controller build and config
// (promote.hpp). Both run as `zimp` child processes (deploy/ may not link checks/), the binary
// under test given the way replay and session find it: $ZIMP_CONTROLLER_BIN.
#include "zimp/deploy/promote.hpp"

#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"
#include "zimp/controller/node_config.hpp"
#include "utc_time.hpp"

namespace zimp::deploy {
namespace fs = std::filesystem;

namespace {

// Sessions as processes: in process, `zimp session` would step its own linked controller, not the
// binary under test.
constexpr const char* kSessionCommand = "{zimp} session --scenario {scenario} --out {out} --execution processes --json";

std::string fresh_work_dir(const std::string& base) {
  const fs::path parent = base.empty() ? fs::temp_directory_path() : fs::path(base);
  make_directories(parent.string());
  std::string tmpl = (parent / "zimp-promote-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw InputError(parent.string() + ": cannot make a work folder");
  return fs::absolute(tmpl).string();
}

// Runs a child to its end, its stdout in `out`, its stderr in `err` and passed on to ours as it
// comes (the campaign's progress lines).
ExitStatus run_forwarding(const std::string& name, const std::vector<std::string>& argv, const std::string& out,
                          const std::string& err) {
  Process p = Process::start({name, argv, out, err});
  std::streamoff done = 0;
  auto forward = [&] {
    std::ifstream f(err, std::ios::binary);
    f.seekg(done);
    const std::string chunk((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    done += static_cast<std::streamoff>(chunk.size());
    std::cerr << chunk << std::flush;
  };
  for (;;) {
    const std::optional<ExitStatus> st = p.wait_for(0.25);
    forward();
    if (st) return *st;
  }
}

std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// Strings naming a file relative to `dir` made absolute (as zimp campaign would resolve them), so the copy stands alone elsewhere.
void absolutize(YAML::Node node, const fs::path& dir) {
  if (node.IsScalar()) {
    const std::string s = node.Scalar();
    std::error_code ec;
    if (!s.empty() && !fs::path(s).is_absolute() && fs::is_regular_file(dir / s, ec)) node = fs::absolute(dir / s).lexically_normal().string();
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) absolutize(node[i], dir);
  } else if (node.IsMap()) {
    for (auto kv : node) absolutize(kv.second, dir);
  }
}

// The campaign with `scenario.controller` set to the config under test, written into `work`.
// Returns its path and the base scenario's.
std::pair<std::string, std::string> derive_campaign(const std::string& campaign, const std::string& config, const std::string& work) {
  YAML::Node root;
  try {
    root = YAML::Load(read_text_file(campaign));
  } catch (const YAML::Exception& e) {
    throw InputError(campaign + ": not YAML (" + e.msg + ")");
  }
  YAML::Node c = root["campaign"];
  if (!c.IsMap()) throw InputError(campaign + ": campaign: missing (not a campaign file)");
  absolutize(c, fs::path(campaign).parent_path());
  if (!c["base_scenario"].IsScalar()) throw InputError(campaign + ": campaign.base_scenario: missing");
  if (!c["set"]) c["set"] = YAML::Node(YAML::NodeType::Map);
  c["set"]["scenario.controller"] = fs::absolute(config).lexically_normal().string();
  YAML::Emitter e;
  e << root;
  const std::string path = work + "/promotion_campaign.yaml";
  write_text_file(path, std::string("# ") + campaign + " for `zimp promote`, scenario.controller set to the config under test\n" +
                            e.c_str() + "\n");
  return {path, c["base_scenario"].Scalar()};
}

std::string basename_of(const std::string& p) { return fs::path(p).filename().string(); }

Verdict suite_verdict(const ExitStatus& st, const std::string& out, const std::string& err, const std::string& suite,
                      PromotionRecord& rec) {
  if (st.code == kExitBadInput && st.signal == 0) throw InputError("zimp promote: the golden suite: " + last_line(err));
  Verdict v{"replay_suite", false, ""};
  if (st.signal != 0 || (st.code != kExitOk && st.code != kExitFailed)) {
    v.detail = "zimp replay --suite " + suite + " " + st.describe() + ": " + last_line(err);
    return v;
  }
  const nlohmann::json doc = parse_json(read_text_file(out), out);
  int identical = 0, total = 0;
  std::string diffs;
  for (const nlohmann::json& s : doc.value("sessions", nlohmann::json::array())) {
    ++total;
    if (s.value("identical", false)) {
      ++identical;
      continue;
    }
    std::string where = basename_of(s.value("log", "?")) + " " + s.value("node", "?");
    if (s.contains("first_divergence") && s["first_divergence"].is_object()) {
      const nlohmann::json& d = s["first_divergence"];
      where += " at " + d.value("channel", "?") + "." + d.value("field", "?") + " seq " + d.value("seq", nlohmann::json(0)).dump();
    }
    diffs += (diffs.empty() ? "" : "; ") + where;
  }
  for (const nlohmann::json& s : doc.value("sessions", nlohmann::json::array())) {
    if (s.value("node", "") == "zimp-controller" && s.contains("replay_build")) rec.extra["controller_build"] = s["replay_build"];
  }
  v.pass = st.code == kExitOk && doc.value("identical", false) && total > 0;
  v.detail = std::to_string(identical) + " of " + std::to_string(total) + " replays bit for bit" + (diffs.empty() ? "" : "; differ: " + diffs);
  return v;
}

// Which binary ran as the session's controller (session.json's processes).
std::string session_controller(const fs::path& run_dir) {
  const fs::path p = run_dir / "session.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) return "";
  const nlohmann::json doc = parse_json(read_text_file(p.string()), p.string());
  for (const nlohmann::json& proc : doc.value("processes", nlohmann::json::array())) {
    if (proc.value("name", "") == "controller" && proc.contains("argv") && !proc["argv"].empty()) return proc["argv"][0].get<std::string>();
  }
  return "";
}

std::vector<Verdict> campaign_verdicts(const ExitStatus& st, const std::string& out, const std::string& err,
                                       const std::string& campaign_out, const std::string& binary) {
  if (st.code == kExitBadInput && st.signal == 0) throw InputError("zimp promote: the check campaign: " + last_line(err));
  std::vector<Verdict> vs;
  if (st.signal != 0 || (st.code != kExitOk && st.code != kExitFailed)) {
    vs.push_back({"campaign", false, "zimp campaign " + st.describe() + ": " + last_line(err)});
    return vs;
  }
  const nlohmann::json doc = parse_json(read_text_file(out), out);
  for (const char* list : {"failures", "missing"}) {
    for (const nlohmann::json& f : doc.value(list, nlohmann::json::array())) {
      vs.push_back({"campaign/" + f.value("run", "?"), false, std::string(list) == "failures" ? "session failed: " + f.value("error", "")
                                                                                              : "not run: " + f.value("error", "")});
    }
  }
  const fs::path runs = fs::path(campaign_out) / "runs";
  std::vector<fs::path> dirs;
  std::error_code ec;
  if (fs::is_directory(runs, ec)) {
    for (const auto& e : fs::directory_iterator(runs)) {
      if (e.is_directory()) dirs.push_back(e.path());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    const fs::path vp = d / "verdict.json";
    if (!fs::exists(vp, ec)) continue;  // a failed session: listed above
    const nlohmann::json verdict = parse_json(read_text_file(vp.string()), vp.string());
    Verdict v{"campaign/" + d.filename().string(), verdict.value("pass", false), ""};
    std::string failed;
    for (const nlohmann::json& inv : verdict.value("invariants", nlohmann::json::array())) {
      if (inv.is_object() && !inv.value("pass", true)) failed += (failed.empty() ? "" : ", ") + inv.value("name", "?");
    }
    v.detail = v.pass ? "every invariant passed" : "failed: " + (failed.empty() ? std::string("see ") + vp.string() : failed);
    // The session must have run the binary under test, not one found elsewhere.
    const std::string ran = session_controller(d);
    if (ran.empty() || fs::absolute(ran).lexically_normal() != fs::absolute(binary).lexically_normal()) {
      v.pass = false;
      v.detail = "the session's controller was '" + ran + "', not " + binary;
    }
    vs.push_back(v);
  }
  if (vs.empty()) vs.push_back({"campaign", false, "no session ran"});
  return vs;
}

}  // namespace

PromotionRecord run_promote(const PromoteOptions& o) {
  PromotionRecord rec;
  rec.subject = hash_subject(o.controller, o.config);
  const std::string binary = rec.subject.binary.path, config = rec.subject.config.path;
  const controller::ControllerParams params = controller::load_controller_params(config);  // refused: bad input, named here
  const std::string suite_dir = o.suite.empty() ? default_golden_suite(o.datasets_dir, params) : o.suite;
  std::error_code ec;
  if (!fs::is_directory(suite_dir, ec)) throw InputError("--suite '" + suite_dir + "': not a folder");
  if (!fs::is_regular_file(o.campaign, ec)) throw InputError(o.campaign + ": cannot read (no such file)");
  rec.created_utc = utc_now("%Y-%m-%dT%H:%M:%SZ");

  const std::string work = fresh_work_dir(o.work_dir);
  const std::string env = "ZIMP_CONTROLLER_BIN=" + binary;
  const auto [campaign, base_scenario] = derive_campaign(o.campaign, config, work);
  rec.datasets = hash_tree(suite_dir);
  for (const FileHash& f : hash_tree(o.campaign)) rec.datasets.push_back(f);
  for (const FileHash& f : hash_tree(base_scenario)) rec.datasets.push_back(f);
  for (const FileHash& f : files_named_by(base_scenario)) rec.datasets.push_back(f);

  std::cerr << "zimp promote: " << binary << " with " << config << "\n"
            << "zimp promote: [1/2] golden replay suite " << suite_dir << " (work folder " << work << ")\n";
  const std::vector<std::string> suite_argv = {"env", env, o.zimp, "replay", "--suite", suite_dir, "--config", config, "--json"};
  const ExitStatus suite_st = run_forwarding("replay suite", suite_argv, work + "/suite.json", work + "/suite.err");
  const Verdict suite = suite_verdict(suite_st, work + "/suite.json", work + "/suite.err", suite_dir, rec);
  rec.verdicts.push_back(suite);
  std::cerr << "zimp promote: replay suite " << (suite.pass ? "PASS" : "FAIL") << ": " << suite.detail << "\n";

  std::cerr << "zimp promote: [2/2] check campaign " << o.campaign << " (sessions as processes, " << o.jobs << " at once)\n";
  const std::string campaign_out = work + "/campaign";
  const std::vector<std::string> campaign_argv = {"env", env, o.zimp, "campaign", campaign, "--out", campaign_out, "--jobs",
                                                  std::to_string(o.jobs), "--session-command", kSessionCommand, "--json"};
  const ExitStatus campaign_st = run_forwarding("campaign", campaign_argv, work + "/campaign.json", work + "/campaign.err");
  for (const Verdict& v : campaign_verdicts(campaign_st, work + "/campaign.json", work + "/campaign.err", campaign_out, binary)) {
    rec.verdicts.push_back(v);
    std::cerr << "zimp promote: " << v.name << " " << (v.pass ? "PASS" : "FAIL") << ": " << v.detail << "\n";
  }

  rec.passed = std::all_of(rec.verdicts.begin(), rec.verdicts.end(), [](const Verdict& v) { return v.pass; });
  rec.extra["work_dir"] = work;
  rec.extra["commands"] = {suite_argv, campaign_argv};
  rec.extra["finished_utc"] = utc_now("%Y-%m-%dT%H:%M:%SZ");
  write_record(o.records_dir, rec);
  std::cerr << "zimp promote: " << (rec.passed ? "PROMOTED" : "NOT PROMOTED") << ": record " << record_path(o.records_dir, rec.subject)
            << "\n";
  return rec;
}

std::string default_golden_suite(const std::string& datasets_dir, const controller::ControllerParams& config) {
  return (fs::path(datasets_dir) / (config.mpc.apply_after_ticks > 0 ? "sessions_live" : "sessions")).string();
}

}  // namespace zimp::deploy
