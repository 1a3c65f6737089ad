#pragma once
// Where the `adcs-bench run` jobs of a campaign or a tune batch execute (issue 16):
//   local  the run pool of this machine (run_pool.hpp), J at a time; the default.
//   slurm  one Slurm job array per batch (slurm_executor.hpp): task k = job k, one `adcs-bench run` on a
//          bus of its own on its node; the jobs' files (scenario, run directory) must be on a filesystem
//          the compute nodes share with this one (docs/bench.md "On a cluster").
// Both report each job's outcome through the same callback with the same JobOutcome, so campaign.json
// and tune.json are assembled by the same code whichever executor ran the jobs.
#include <functional>
#include <string>
#include <vector>

#include "adcs/bench/campaign/run_pool.hpp"

namespace adcs::bench::campaign {

enum class ExecutorKind { Local, Slurm };

struct SlurmOptions {
  std::string partition;               // sbatch --partition (empty: the cluster's default)
  std::string account;                 // sbatch --account
  std::string timeLimit = "02:00:00";  // sbatch --time per task ([D-]HH:MM:SS or minutes)
  int cpusPerTask = 1;                 // a lock-step run keeps about one core busy (the two processes alternate)
  std::vector<std::string> extraArgs;  // appended to the sbatch command line as given
  double poll_s = 2.0;                 // squeue period while waiting
  bool wait = true;                    // false: submit and return (`adcs-bench campaign collect DIR` later)
};

struct ExecutorOptions {
  ExecutorKind kind = ExecutorKind::Local;
  SlurmOptions slurm;
};

// "local" / "slurm"; nullopt-like false on anything else.
bool parseExecutorKind(const std::string& text, ExecutorKind& out);
const char* executorName(ExecutorKind kind);

// Runs the jobs on the chosen executor (pool.jobs = the local pool's width or the array's %P).
// batchDir: the Slurm executor's folder for this batch (job script, task list, Slurm logs, job id),
// which must be on the shared filesystem; unused by the local executor.
PoolResult executeJobs(const std::vector<RunJob>& jobs, const PoolOptions& pool, const ExecutorOptions& executor,
                       const std::string& batchDir, const std::function<void(std::size_t, const JobOutcome&)>& onDone = {});

}  // namespace adcs::bench::campaign
