// The Slurm backend of `zimp campaign`: sbatch of one job array, squeue to follow it.
#include "zimp/checks/campaign_slurm.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/common/process.hpp"

namespace zimp::checks {
namespace {

namespace fs = std::filesystem;

struct ProcessResult {
  int exit_code = 0;
  std::string out, err;
};

// Runs argv[0] from PATH with stdout and stderr in files under `scratch` and waits for it.
// InputError when the program is not on PATH.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& scratch) {
  make_directories(scratch);
  const std::string out_path = scratch + "/" + argv[0] + ".out", err_path = scratch + "/" + argv[0] + ".err";
  if (!find_program(argv[0])) throw InputError(argv[0] + ": not found on PATH (Slurm's client commands are needed on this machine)");
  Process p = Process::start({argv[0], argv, out_path, err_path});
  ProcessResult r;
  r.exit_code = p.wait().shell_code();
  r.out = read_text_file(out_path);
  r.err = read_text_file(err_path);
  return r;
}

std::string first_line(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \n\t");
  if (start == std::string::npos) return "";
  return text.substr(start, text.find('\n', start) - start);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string jobs_path(const std::string& out_dir) { return out_dir + "/slurm/jobs.json"; }

nlohmann::json read_jobs(const std::string& out_dir) {
  const std::string path = jobs_path(out_dir);
  if (!fs::exists(path)) return nlohmann::json::array();
  nlohmann::json jobs = parse_json(read_text_file(path), path);
  if (!jobs.is_array()) throw InputError(path + ": expected an array of submissions");
  return jobs;
}

// The batch script every array task runs: the task verb, which finds its run by the index.
std::string batch_script(const CampaignFile& campaign, const SlurmSubmitOptions& o) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  return "#!/bin/sh\n# zimp campaign " + campaign.name + " (" + campaign.path +
         "): one session per array task, written by `zimp campaign --backend slurm`.\n"
         "exec " + quote(o.zimp_path) + " campaign task " + quote(o.out_dir) + " --index \"$SLURM_ARRAY_TASK_ID\"\n";
}

}  // namespace

std::string array_spec(const std::vector<std::size_t>& indices) {
  std::ostringstream s;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    s << (i ? "," : "") << indices[i];
    if (j > i) s << "-" << indices[j];
    i = j + 1;
  }
  return s.str();
}

std::vector<std::string> recorded_jobs(const std::string& out_dir) {
  std::vector<std::string> ids;
  for (const auto& job : read_jobs(out_dir)) ids.push_back(job.value("job_id", ""));
  return ids;
}

std::vector<QueuedTask> queued_tasks(const std::vector<std::string>& job_ids, const std::string& scratch_dir) {
  if (job_ids.empty()) return {};
  // All of our jobs, one line per array task, filtered here: squeue -j fails outright for
  // a job id the controller has already forgotten.
  const ProcessResult r = run_process({"squeue", "--me", "--noheader", "--array", "--format=%F %K %T"}, scratch_dir);
  if (r.exit_code != 0) {
    const std::string line = first_line(r.err + r.out);
    throw InputError(line.starts_with("squeue:") ? line : "squeue: " + line);
  }
  const std::set<std::string> ours(job_ids.begin(), job_ids.end());
  std::vector<QueuedTask> queued;
  std::istringstream lines(r.out);
  std::string job, task, state;
  while (lines >> job >> task >> state) {
    if (!ours.count(job)) continue;
    // With --array every task is its own line, so the task field is one index.
    if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;
    queued.push_back({static_cast<std::size_t>(std::stoul(task)), state});
  }
  return queued;
}

SlurmSubmission submit_campaign_array(const CampaignFile& campaign, const std::vector<CampaignRun>& runs, const SlurmSubmitOptions& o) {
  const std::string slurm_dir = o.out_dir + "/slurm";
  make_directories(slurm_dir);
  nlohmann::json jobs = read_jobs(o.out_dir);
  std::set<std::size_t> queued;
  if (!jobs.empty()) {
    for (const QueuedTask& t : queued_tasks(recorded_jobs(o.out_dir), slurm_dir)) queued.insert(t.index);
  }
  SlurmSubmission s;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (fs::exists(o.out_dir + "/runs/" + runs[i].id + "/verdict.json")) {
      ++s.finished;
    } else if (queued.count(i)) {
      ++s.queued;
    } else {
      s.indices.push_back(i);
    }
  }
  if (s.indices.empty()) return s;
  s.array = array_spec(s.indices);
  write_text_file(slurm_dir + "/array.sh", batch_script(campaign, o));
  fs::permissions(slurm_dir + "/array.sh", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::string array_arg = "--array=" + s.array;
  if (o.max_running > 0) array_arg.append("%").append(std::to_string(o.max_running));
  std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=zimp-" + campaign.name, array_arg,
                                   "--output=" + slurm_dir + "/%A_%a.out", "--chdir=" + o.out_dir};
  if (!o.partition.empty()) argv.push_back("--partition=" + o.partition);
  argv.insert(argv.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  argv.push_back(slurm_dir + "/array.sh");
  const ProcessResult r = run_process(argv, slurm_dir);
  if (r.exit_code != 0) throw InputError("sbatch refused the job array: " + first_line(r.err + r.out));
  const std::string printed = first_line(r.out);
  const std::string id = printed.substr(0, printed.find(';'));  // --parsable: "ID[;CLUSTER]"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("sbatch: no job id in its output '" + printed + "'");
  }
  s.job_id = id;
  jobs.push_back({{"job_id", id}, {"array", s.array}, {"indices", s.indices}, {"submitted_utc", utc_now()}});
  write_text_file(jobs_path(o.out_dir), jobs.dump(2) + "\n");
  return s;
}

void wait_for_campaign(const std::string& out_dir, double poll_s, const std::function<void(const std::vector<QueuedTask>&)>& progress) {
  const std::vector<std::string> ids = recorded_jobs(out_dir);
  if (ids.empty()) throw InputError(jobs_path(out_dir) + ": no Slurm submission to wait for (`zimp campaign FILE --backend slurm`)");
  // A busy controller times squeue out now and then: only kKeptFailures in a row end the wait.
  constexpr int kKeptFailures = 5;
  for (int failures = 0;; std::this_thread::sleep_for(std::chrono::duration<double>(poll_s))) {
    std::vector<QueuedTask> queued;
    try {
      queued = queued_tasks(ids, out_dir + "/slurm");
      failures = 0;
    } catch (const InputError& e) {
      if (++failures == kKeptFailures) throw;
      std::cerr << "zimp campaign collect: " << e.what() << " (retrying)\n";
      continue;
    }
    progress(queued);
    if (queued.empty()) return;
  }
}

}  // namespace zimp::checks
