#pragma once
// Runs many `adcs-bench run` children in parallel (issue 7: campaigns and tuning use every core through
// the bus; bench/ must not link plant/ or flight/, ARCHITECTURE.md). Each job gets its own UDP bus
// block (16 ports, docs/transports.md) that no other running job of the pool holds and that was free
// when probed, so concurrent lock-step runs never share a bus. A terminal shows a progress bar
// (runs done / total, failures, ETA); otherwise the pool is quiet.
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "adcs/bench/child_process.hpp"

namespace adcs::bench::campaign {

struct RunJob {
  std::string scenario;  // the per-run scenario file
  std::string outDir;    // its run directory (created; the child's output goes to outDir/harness.log)
};

struct PoolOptions {
  std::string benchExe;            // adcs-bench; default: this executable (/proc/self/exe)
  std::string clock = "lockstep";
  int jobs = 1;
  std::string plantdPath;          // passed as --plantd / --fsw when set
  std::string fswPath;
  std::uint16_t firstPort = 48400;  // UDP blocks firstPort + 16 k, k in [0, blocks)
  int blocks = 600;
  bool progress = false;           // draw the bar on stderr (callers pass isatty(stderr))
  std::string label = "runs";
};

struct JobOutcome {
  bool started = false;
  ExitStatus status;
  std::string bus;
  double wall_s = 0.0;
  std::string logPath;
  std::string error;  // spawn failure
  std::string note;   // the executor's own words on how the job ended (Slurm: job id, state, Slurm log)
  bool ok() const { return started && status.success(); }
};

struct PoolResult {
  std::vector<JobOutcome> outcomes;  // same order as the jobs
  bool interrupted = false;          // SIGINT/SIGTERM: the running jobs were stopped, the rest not started
};

// onDone(index, outcome) runs in the calling thread as each job ends.
PoolResult runJobs(const std::vector<RunJob>& jobs, const PoolOptions& options,
                   const std::function<void(std::size_t, const JobOutcome&)>& onDone = {});

// SIGINT / SIGTERM are caught (not fatal) while one of these lives; the previous handlers come back at
// its end. Used by the pool and the Slurm executor to stop their runs in order.
class InterruptCatcher {
 public:
  InterruptCatcher();
  ~InterruptCatcher();
  InterruptCatcher(const InterruptCatcher&) = delete;
  InterruptCatcher& operator=(const InterruptCatcher&) = delete;
  bool caught() const;

 private:
  struct sigaction oldInt_ {}, oldTerm_{};
};

// "42s", "3m07s", "2h05m"; "--" for a negative or absurd value (progress lines).
std::string formatDuration(double s);

// The adcs-bench argument vector of one job (without the executable), for the reproduce line.
std::vector<std::string> runArguments(const RunJob& job, const PoolOptions& options, const std::string& bus);

}  // namespace adcs::bench::campaign
