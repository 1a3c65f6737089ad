#include "adcs/bench/campaign/executor.hpp"

#include "adcs/bench/campaign/slurm_executor.hpp"

namespace adcs::bench::campaign {

bool parseExecutorKind(const std::string& text, ExecutorKind& out) {
  if (text == "local") {
    out = ExecutorKind::Local;
    return true;
  }
  if (text == "slurm") {
    out = ExecutorKind::Slurm;
    return true;
  }
  return false;
}

const char* executorName(ExecutorKind kind) { return kind == ExecutorKind::Slurm ? "slurm" : "local"; }

PoolResult executeJobs(const std::vector<RunJob>& jobs, const PoolOptions& pool, const ExecutorOptions& executor,
                       const std::string& batchDir, const std::function<void(std::size_t, const JobOutcome&)>& onDone) {
  if (executor.kind == ExecutorKind::Local || jobs.empty()) return runJobs(jobs, pool, onDone);
  auto batch = submitSlurmArray(jobs, pool, executor.slurm, batchDir);
  if (!batch) {
    // Nothing ran: every job is reported as not started, with sbatch's words.
    PoolResult r;
    r.outcomes.resize(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      r.outcomes[k].error = batch.error();
      if (onDone) onDone(k, r.outcomes[k]);
    }
    return r;
  }
  return waitSlurmArray(*batch, jobs, pool, executor.slurm, onDone);
}

}  // namespace adcs::bench::campaign
