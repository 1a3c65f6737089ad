#pragma once
// The Slurm executor (issue 16): a batch of `adcs-bench run` jobs as ONE job array,
//   sbatch --array=0-(N-1)%P --time T [--partition] [--account] [extra args] BATCH/job.sh
// Task k reads line k of BATCH/tasks.tsv (scenario, run directory), takes a UDP port block of its own
// on its node (an atomic mkdir lock under /tmp/adcs-bench-bus-<uid>, whose ports /proc/net/udp shows
// unused, released when the task ends, reclaimed from a dead task), runs
//   adcs-bench run SCENARIO --bus udp:PORT --clock C --out RUN_DIR --quiet   (output: RUN_DIR/harness.log)
// and writes RUN_DIR/slurm-task.exit ("code start_s end_s port host"). The waiting side polls
// `squeue -r --states=all` for the tasks' states (pending / running / done / failed) and the exit files
// for the codes, so a job that Slurm ended (TIMEOUT, CANCELLED, NODE_FAIL, OUT_OF_MEMORY) is reported
// with its state and its Slurm log BATCH/logs/task-K.log even though it wrote no exit file.
// Slurm's client programs find the cluster as usual (SLURM_CONF or /etc/slurm/slurm.conf).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/bench/campaign/executor.hpp"

namespace adcs::bench::campaign {

struct SlurmBatch {
  std::string jobId;     // the array's job id (sbatch --parsable)
  std::string dir;       // BATCH
  std::size_t tasks = 0;
};

// The job script of a batch (bash), with the adcs-bench run arguments baked in.
std::string slurmJobScript(const std::string& batchDir, const std::string& benchExe, const PoolOptions& pool);
// The sbatch argument vector (without "sbatch"), e.g. for --array=0-5%2 and the options.
std::vector<std::string> sbatchArguments(const SlurmOptions& slurm, const std::string& batchDir, std::size_t tasks,
                                         int parallel, const std::string& jobName);

// Writes BATCH/tasks.tsv, BATCH/job.sh, submits, records the job id in BATCH/job-id.
tl::expected<SlurmBatch, std::string> submitSlurmArray(const std::vector<RunJob>& jobs, const PoolOptions& pool,
                                                       const SlurmOptions& slurm, const std::string& batchDir);
// A batch submitted earlier (BATCH/job-id and BATCH/tasks.tsv), for `campaign collect`.
tl::expected<SlurmBatch, std::string> readSlurmBatch(const std::string& batchDir);

// Waits until every task has ended, reporting each through onDone as it ends (same order guarantee as
// the local pool: once per job, in the calling thread). SIGINT/SIGTERM cancels the array (scancel).
PoolResult waitSlurmArray(const SlurmBatch& batch, const std::vector<RunJob>& jobs, const PoolOptions& pool,
                          const SlurmOptions& slurm, const std::function<void(std::size_t, const JobOutcome&)>& onDone);

// `squeue -r -h -o %K|%T` lines of one array: task index -> state (PENDING, RUNNING, COMPLETED, ...).
// Lines that do not parse are ignored; a pending range "0-5%2" (not expanded) counts each index.
std::map<std::size_t, std::string> parseSqueueStates(const std::string& text);

struct TaskExit {
  int code = 0;
  double start_s = 0.0, end_s = 0.0;  // CLOCK_REALTIME of the task's node
  std::string port, host;
};
std::optional<TaskExit> readTaskExit(const std::string& path);

// True for a Slurm state in which the task will not run (any more).
bool slurmStateFinal(const std::string& state);

}  // namespace adcs::bench::campaign
