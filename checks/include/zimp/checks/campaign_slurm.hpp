#pragma once
// `zimp campaign FILE --backend slurm`: the grid as ONE Slurm job array, one session per array
// task (`zimp campaign task OUT --index I`, the same run_campaign_session as the local backend),
// and what `zimp campaign collect --wait` needs to follow it (squeue). Submissions are kept in
// OUT/slurm/jobs.json; the batch script and each task's output in OUT/slurm/.

#include <cstddef>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "zimp/checks/campaign_file.hpp"

namespace zimp::checks {

struct SlurmSubmitOptions {
  std::string out_dir;    // absolute: the tasks run elsewhere, in another working directory
  std::string zimp_path;  // the zimp the tasks run (absolute, on a filesystem the nodes share)
  std::string partition;  // "" for the cluster's default
  int max_running = 0;    // at most this many tasks at once (--array=...%N); 0: as the cluster allows
  std::vector<std::string> sbatch_args;  // passed through (--time=30, --cpus-per-task=2, ...)
};

struct SlurmSubmission {
  std::string job_id;                // "" when nothing was left to submit
  std::string array;                 // sbatch --array spec, "0-3,6"
  std::vector<std::size_t> indices;  // grid indices submitted
  std::size_t finished = 0;          // runs with a verdict already (not submitted again)
  std::size_t queued = 0;            // runs still pending or running from an earlier submission
};

// Submits every run without a verdict.json that no earlier submission still has queued or
// running. InputError (one line) when sbatch is not on PATH or refuses the job.
SlurmSubmission submit_campaign_array(const CampaignFile& campaign, const std::vector<CampaignRun>& runs,
                                      const SlurmSubmitOptions& options);

// "0-3,5,7-9" from sorted, distinct indices.
std::string array_spec(const std::vector<std::size_t>& indices);

// The job ids OUT/slurm/jobs.json records (oldest first; empty when none).
std::vector<std::string> recorded_jobs(const std::string& out_dir);

struct QueuedTask {
  std::size_t index;
  std::string state;  // squeue's: PENDING, RUNNING, COMPLETING, ...
};
// The array tasks of `job_ids` that squeue still lists. InputError when squeue is missing or fails.
std::vector<QueuedTask> queued_tasks(const std::vector<std::string>& job_ids, const std::string& scratch_dir);

// Polls squeue every `poll_s` until no task of the recorded jobs is queued; `progress` gets the
// queue after each poll. InputError when OUT has no submission, or squeue failed 5 polls in a row.
void wait_for_campaign(const std::string& out_dir, double poll_s, const std::function<void(const std::vector<QueuedTask>&)>& progress);

}  // namespace zimp::checks
