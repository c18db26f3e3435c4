#include <fcntl.h>
#include <sys/file.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "zimp/checks/campaign.hpp"
#include "zimp/checks/log_check.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"

namespace zimp::checks {
namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
  return s;
}

// The log a session wrote: the "log" of its JSON output, else the first .lcmlog under its folder.
std::string find_log(const std::string& dir, const std::string& session_stdout) {
  try {
    const auto j = nlohmann::json::parse(session_stdout);
    if (j.is_object() && j.contains("log") && j["log"].is_string()) return j["log"].get<std::string>();
  } catch (const std::exception&) {
  }
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && (name.ends_with(".lcmlog") || name.ends_with(".lcmlog.zst"))) found.push_back(e.path().string());
  }
  std::sort(found.begin(), found.end());
  return found.empty() ? "" : found.front();
}

// A run's lock, OUT/runs/ID.lock, held from before its folder is cleared until its session and
// every child of it have ended: the session inherits the descriptor (so its children do too),
// and a resumed campaign waits here for a session still running after an interruption (one
// started by a shell command that forks, say; sessions themselves die with their campaign)
// before it clears the folder the earlier one would still write into.
class RunLock {
 public:
  RunLock(const std::string& path, const std::string& id) : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) return;  // no lock possible (read-only folder): the writes that follow fail with a clear error
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      std::cerr << "zimp campaign: " << id << ": waiting for its earlier session (still running after an interruption)\n";
      while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
      }
    }
  }
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

std::vector<double> read_margins(const std::string& path) {
  std::vector<double> m;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    try {
      m.push_back(std::stod(line));
    } catch (const std::exception&) {
    }
  }
  return m;
}

}  // namespace

RunOutcome load_run_outcome(const CampaignRun& run, const std::string& out_dir) {
  RunOutcome r;
  r.run = run;
  const std::string dir = out_dir + "/runs/" + run.id;
  if (fs::exists(dir + "/verdict.json")) {
    try {
      r.verdict = nlohmann::json::parse(read_text_file(dir + "/verdict.json"));
      r.margins = read_margins(dir + "/margins.csv");
      r.checked = r.reused = true;
      return r;
    } catch (const std::exception& e) {
      r.error = std::string("unreadable verdict.json: ") + e.what();
      return r;
    }
  }
  if (fs::exists(dir + "/failed.json")) {
    try {
      r.error = nlohmann::json::parse(read_text_file(dir + "/failed.json")).value("error", "failed");
    } catch (const std::exception&) {
      r.error = "failed (unreadable failed.json)";
    }
    return r;
  }
  r.missing = true;
  r.error = fs::exists(dir) ? "started, no result (still running, or killed)" : "not run";
  return r;
}

RunOutcome run_campaign_session(const CampaignFile& campaign, const CampaignRun& run, const CampaignOptions& o) {
  const std::string dir = o.out_dir + "/runs/" + run.id;
  const std::string verdict_path = dir + "/verdict.json";
  if (fs::exists(verdict_path) && !o.recheck) {
    RunOutcome kept = load_run_outcome(run, o.out_dir);
    if (kept.checked) return kept;  // unreadable: run it again
  }
  RunOutcome r;
  r.run = run;
  // --recheck: the kept session's log is checked again; nothing is run.
  std::string out, log;
  int code = 0;
  if (o.recheck && fs::exists(dir + "/session.out")) {
    out = read_text_file(dir + "/session.out");
    log = find_log(dir, out);
  }
  if (log.empty()) {
    const RunLock lock(o.out_dir + "/runs/" + run.id + ".lock", run.id);
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_text_file(dir + "/scenario.yaml", run.scenario_yaml);
    std::string cmd = o.session_command.empty() ? campaign.session_command : o.session_command;
    cmd = replace_all(cmd, "{zimp}", shell_quote(o.zimp_path));
    cmd = replace_all(cmd, "{scenario}", shell_quote(dir + "/scenario.yaml"));
    cmd = replace_all(cmd, "{out}", shell_quote(dir));
    write_text_file(dir + "/command.sh", cmd + "\n");
    ProcessSpec spec{"session " + run.id, {"/bin/sh", "-c", cmd}, dir + "/session.out", dir + "/session.err"};
    if (lock.fd() >= 0) spec.inherited_fds.push_back(lock.fd());
    code = Process::start(spec).wait().shell_code();
    out = fs::exists(dir + "/session.out") ? read_text_file(dir + "/session.out") : "";
    log = find_log(dir, out);
  }
  if (log.empty()) {
    std::string err = fs::exists(dir + "/session.err") ? read_text_file(dir + "/session.err") : "";
    if (err.size() > 300) err = err.substr(err.size() - 300);
    r.error = "session exited " + std::to_string(code) + " without a log" + (err.empty() ? "" : ": " + err);
  } else {
    try {
      LogCheckOptions lo;
      lo.log_path = log;
      lo.scenario_path = dir + "/scenario.yaml";
      lo.config_dir = default_config_dir();
      lo.record_series = true;
      const LogCheckResult c = check_log(lo);
      r.verdict = to_json(c.verdict);
      r.verdict["log"] = log;
      r.verdict["session_exit_code"] = code;
      r.verdict["run"] = run.id;
      nlohmann::json labels = nlohmann::json::object();
      for (std::size_t a = 0; a < campaign.axes.size(); ++a) labels[campaign.axes[a].name] = run.labels[a];
      r.verdict["labels"] = labels;
      std::ostringstream m;
      m.precision(17);  // round-trips exactly: a resumed campaign aggregates the same numbers
      m << "margin_m\n";
      for (const TickSample& t : c.series.ticks) {
        if (std::isfinite(t.margin)) {
          m << t.margin << "\n";
          r.margins.push_back(t.margin);
        }
      }
      write_text_file(dir + "/margins.csv", m.str());
      write_text_file(verdict_path, r.verdict.dump(2) + "\n");  // last: marks the run done
      r.checked = true;
    } catch (const std::exception& e) {
      r.error = std::string("check failed: ") + e.what();
    }
  }
  if (!r.error.empty()) write_text_file(dir + "/failed.json", nlohmann::json{{"error", r.error}, {"exit_code", code}}.dump(2) + "\n");
  return r;
}

void write_campaign_record(const std::string& out_dir, const std::string& campaign_path, const std::string& session_command) {
  make_directories(out_dir);
  write_text_file(out_dir + "/campaign.yaml", read_text_file(campaign_path));
  const nlohmann::json record = {{"file", fs::absolute(campaign_path).lexically_normal().string()}, {"session_command", session_command}};
  write_text_file(out_dir + "/campaign.json", record.dump(2) + "\n");
}

CampaignRecord read_campaign_record(const std::string& out_dir) {
  if (!fs::exists(out_dir + "/campaign.json") || !fs::exists(out_dir + "/campaign.yaml")) {
    throw InputError(out_dir + ": not a campaign folder (no campaign.json and campaign.yaml; run `zimp campaign FILE --out " +
                          out_dir + "` first)");
  }
  const nlohmann::json record = parse_json(read_text_file(out_dir + "/campaign.json"), out_dir + "/campaign.json");
  if (!record.contains("file") || !record["file"].is_string()) throw InputError(out_dir + "/campaign.json: file: expected a path");
  const std::string file = record["file"].get<std::string>();
  CampaignRecord r;
  r.campaign = parse_campaign(read_text_file(out_dir + "/campaign.yaml"), file, fs::path(file).parent_path().string());
  r.session_command = record.value("session_command", "");
  return r;
}

namespace {

std::string duration(double s) {
  std::ostringstream o;
  const int t = static_cast<int>(s + 0.5);
  if (t >= 60) o << t / 60 << "m";
  o << t % 60 << "s";
  return o.str();
}

}  // namespace

std::vector<RunOutcome> run_campaign(const CampaignFile& campaign, const std::vector<CampaignRun>& runs, const CampaignOptions& o) {
  fs::create_directories(o.out_dir + "/runs");
  std::vector<RunOutcome> outcomes(runs.size());
  std::atomic<std::size_t> next{0}, done{0}, failed{0}, reused{0};
  std::mutex out_mutex;
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);

  auto print_progress = [&](bool final) {
    const std::size_t d = done, n = runs.size();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t ran = d - reused;
    const double eta = ran ? elapsed / static_cast<double>(ran) * static_cast<double>(n - d) : 0.0;
    const int width = 30;
    const int fill = n ? static_cast<int>(width * d / n) : width;
    std::ostringstream line;
    line << "[" << std::string(static_cast<std::size_t>(fill), '#') << std::string(static_cast<std::size_t>(width - fill), '.') << "] "
         << d << "/" << n << " sessions, " << failed << " failed, " << reused << " reused, " << duration(elapsed) << " elapsed";
    if (!final && ran) line << ", ~" << duration(eta) << " left";
    std::lock_guard<std::mutex> lock(out_mutex);
    std::cerr << (tty ? "\r" : "") << line.str() << (tty && !final ? "" : "\n") << std::flush;
  };

  auto worker = [&] {
    for (std::size_t i; (i = next++) < runs.size();) {
      outcomes[i] = run_campaign_session(campaign, runs[i], o);
      if (outcomes[i].reused) ++reused;
      if (!outcomes[i].checked) ++failed;
      ++done;
      if (o.progress && !tty) print_progress(false);
    }
  };
  std::vector<std::thread> pool;
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(runs.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  while (o.progress && tty && done < runs.size()) {
    print_progress(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  for (std::thread& t : pool) t.join();
  if (o.progress) print_progress(true);
  return outcomes;
}

}  // namespace zimp::checks
