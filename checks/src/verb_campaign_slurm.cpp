// zimp campaign task DIR --index I        (what each Slurm array task runs)
// zimp campaign collect DIR [--wait] [--poll S] [--json]
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "verbs_internal.hpp"
#include "zimp/checks/campaign.hpp"
#include "zimp/checks/campaign_slurm.hpp"
#include "zimp/common/error.hpp"

namespace zimp::checks {
namespace {

struct TaskOptions {
  std::string out_dir;
  long index = -1;
};

struct CollectOptions {
  std::string out_dir;
  bool wait = false;
  double poll_s = 10.0;
  bool json = false;
};

int run_task(const TaskOptions& o) {
  const CampaignRecord record = read_campaign_record(o.out_dir);
  const std::vector<CampaignRun> runs = expand_campaign(record.campaign);
  if (o.index < 0 || static_cast<std::size_t>(o.index) >= runs.size()) {
    throw InputError(o.out_dir + "/campaign.yaml: --index " + std::to_string(o.index) + " is outside the grid of " +
                          std::to_string(runs.size()) + " runs");
  }
  CampaignOptions co;
  co.out_dir = o.out_dir;
  co.zimp_path = self_path();
  co.session_command = record.session_command;
  const RunOutcome r = run_campaign_session(record.campaign, runs[static_cast<std::size_t>(o.index)], co);
  if (!r.checked) {
    std::cerr << "zimp campaign task: " << r.run.id << ": " << r.error << "\n";
    return kExitFailed;
  }
  std::cout << r.run.id << ": " << (r.reused ? "already checked" : "checked") << ", " << (r.verdict.value("pass", false) ? "pass" : "fail")
            << "\n";
  return kExitOk;
}

// A progress line on stderr when a poll changes the picture: results in OUT against the queue.
void print_wait_progress(const std::string& out, const std::vector<CampaignRun>& runs, const std::vector<QueuedTask>& queued,
                         std::chrono::steady_clock::time_point start, std::string& last) {
  std::size_t checked = 0, failed = 0, running = 0;
  for (const CampaignRun& run : runs) {
    const RunOutcome r = load_run_outcome(run, out);
    checked += r.checked;
    failed += !r.checked && !r.missing;
  }
  for (const QueuedTask& t : queued) running += t.state == "RUNNING" || t.state == "COMPLETING";
  const std::size_t n = runs.size(), done = checked + failed, width = 30, fill = n ? width * done / n : width;
  const auto elapsed = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream line;
  line << "[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << done << "/" << n << " sessions, " << failed
       << " failed, " << running << " running, " << queued.size() - running << " pending";
  if (line.str() == last) return;
  last = line.str();
  std::cerr << last << ", " << elapsed << "s waited\n" << std::flush;
}

int run_collect(const CollectOptions& o) {
  const CampaignRecord record = read_campaign_record(o.out_dir);
  const std::vector<CampaignRun> runs = expand_campaign(record.campaign);
  if (o.wait) {
    const auto start = std::chrono::steady_clock::now();
    std::string last;
    wait_for_campaign(o.out_dir, o.poll_s, [&](const std::vector<QueuedTask>& q) { print_wait_progress(o.out_dir, runs, q, start, last); });
  }
  std::vector<RunOutcome> outcomes;
  for (const CampaignRun& run : runs) outcomes.push_back(load_run_outcome(run, o.out_dir));
  return report_campaign(record.campaign, outcomes, o.out_dir, o.json);
}

}  // namespace

void register_campaign_slurm(CLI::App& campaign, int& exit_code) {
  auto t = std::make_shared<TaskOptions>();
  CLI::App* task = campaign.add_subcommand("task", "run, log and check one session of a campaign folder (what a Slurm array task runs)");
  task->add_option("dir", t->out_dir, "the campaign's output folder (written by `zimp campaign FILE --out DIR`)")->required();
  task->add_option("--index", t->index, "the run's index in the grid ($SLURM_ARRAY_TASK_ID)")->required();
  task->callback([t, &exit_code] { exit_code = run_task(*t); });

  auto c = std::make_shared<CollectOptions>();
  CLI::App* collect = campaign.add_subcommand("collect", "aggregate a campaign folder's results; exit 1 naming missing or failed sessions");
  collect->add_option("dir", c->out_dir, "the campaign's output folder")->required();
  collect->add_flag("--wait", c->wait, "first wait (squeue) until no task of its Slurm job arrays is queued or running");
  collect->add_option("--poll", c->poll_s, "seconds between squeue polls with --wait (default 10)")->check(CLI::PositiveNumber);
  collect->add_flag("--json", c->json, "print one JSON document (the aggregate)");
  collect->callback([c, &exit_code] { exit_code = run_collect(*c); });
}

}  // namespace zimp::checks
