#include "zimp/replay/resim.hpp"

#include <chrono>
#include <filesystem>

#include "node_configs.hpp"
#include "work_dir.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"
#include "zimp/recorder/log_reader.hpp"

namespace zimp::replay {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> session_event(const std::string& log) {
  recorder::LogReader reader(log);
  while (const recorder::LogEvent* ev = reader.next()) {
    if (ev->channel == channel::kSession) return {ev->data, ev->data + ev->size};
  }
  return {};
}

// `zimp check LOG --scenario SCENARIO --json` (this binary): the verdict document.
nlohmann::json check(const std::string& log, const std::string& scenario, const WorkDir& work, const char* name) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string stem = work / name;
  Process p = Process::start({"check", {self, "check", log, "--scenario", scenario, "--json"}, stem + ".json", stem + ".err"});
  const ExitStatus st = p.wait();
  if (!(st.signal == 0 && (st.code == kExitOk || st.code == kExitFailed))) {
    throw InputError("zimp check " + log + ": " + st.describe() + ": " + p.last_stderr_lines(1));
  }
  return parse_json(read_text_file(stem + ".json"), "zimp check " + log);
}

std::vector<VerdictLine> side_by_side(const nlohmann::json& a, const nlohmann::json& b) {
  std::vector<VerdictLine> lines;
  lines.push_back({"pass", a.at("pass"), b.at("pass"), a.at("pass").get<bool>(), b.at("pass").get<bool>()});
  const auto& ma = a.at("metrics");
  const auto& mb = b.at("metrics");
  lines.push_back({"metrics.fell", ma.at("fell"), mb.at("fell"), !ma.at("fell").get<bool>(), !mb.at("fell").get<bool>()});
  auto find = [](const nlohmann::json& inv, const std::string& name) -> const nlohmann::json* {
    for (const auto& i : inv) {
      if (i.at("name") == name) return &i;
    }
    return nullptr;
  };
  for (const auto& i : a.at("invariants")) {
    const std::string name = i.at("name").get<std::string>();
    const nlohmann::json* j = find(b.at("invariants"), name);
    lines.push_back({name, i.at("value"), j != nullptr ? j->at("value") : nlohmann::json(nullptr), i.at("pass").get<bool>(),
                     j != nullptr && j->at("pass").get<bool>()});
  }
  for (const auto& j : b.at("invariants")) {
    const std::string name = j.at("name").get<std::string>();
    if (find(a.at("invariants"), name) == nullptr) lines.push_back({name, nullptr, j.at("value"), false, j.at("pass").get<bool>()});
  }
  return lines;
}

}  // namespace

bool ResimResult::identical() const {
  for (const VerdictLine& l : lines) {
    if (l.changed()) return false;
  }
  return true;
}

ResimResult run_resim(const ResimOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  WorkDir work("resim");
  const std::vector<std::string> configs = write_recorded_configs(session_event(o.log), work / "configs");
  if (configs.empty()) throw InputError(o.log + ": no recorded configs in ZIMP_SESSION: not a simulated session to rerun");
  const std::string& scenario = configs.front();
  if (!o.config.empty()) {  // the new controller config in the recorded one's place (its relative paths resolve there)
    const ScenarioFacts sc = describe_scenario(sim_binary(), scenario);
    write_text_file(sc.controller_config, read_text_file(o.config));
  }
  SessionOptions so;
  so.scenario_path = scenario;
  so.out_dir = o.out_dir.empty() ? work / "session" : o.out_dir;
  so.in_process = o.in_process;
  const SessionResult sr = run_session(so);
  if (!sr.failure.empty()) throw std::runtime_error("the rerun session failed: " + sr.failure);
  ResimResult r;
  r.log = o.log;
  r.resim_log = sr.log_path;
  r.lines = side_by_side(check(o.log, scenario, work, "recorded"), check(sr.log_path, scenario, work, "resimulated"));
  if (o.out_dir.empty()) r.resim_log.clear();  // removed with the scratch folder
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json to_json(const ResimResult& r) {
  nlohmann::json lines = nlohmann::json::array();
  for (const VerdictLine& l : r.lines) {
    lines.push_back({{"name", l.name}, {"recorded", l.recorded}, {"resimulated", l.resimulated},
                     {"recorded_pass", l.recorded_pass}, {"resimulated_pass", l.resimulated_pass}, {"changed", l.changed()}});
  }
  return {{"identical", r.identical()}, {"log", r.log}, {"resimulated_log", r.resim_log.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.resim_log)},
          {"verdicts", lines}, {"wall_time_s", r.wall_time_s}};
}

std::string describe(const ResimResult& r) {
  std::string s = r.log + " rerun closed loop: " + (r.identical() ? "identical verdicts" : "verdicts changed") + "\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-28s %-24s %-24s\n", "", "recorded", "resimulated");
  s += line;
  for (const VerdictLine& l : r.lines) {
    auto cell = [](const nlohmann::json& v, bool pass) { return v.dump() + (pass ? "" : " FAIL"); };
    std::snprintf(line, sizeof line, "  %-28s %-24s %-24s%s\n", l.name.c_str(), cell(l.recorded, l.recorded_pass).c_str(),
                  cell(l.resimulated, l.resimulated_pass).c_str(), l.changed() ? "  <- changed" : "");
    s += line;
  }
  return s;
}

}  // namespace zimp::replay
