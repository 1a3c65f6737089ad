// The executor options of `adcs-bench campaign` and `adcs-bench tune` (executor.hpp).
#include "adcs/bench/campaign/subcommands.hpp"

namespace adcs::bench::campaign {

void addExecutorOptions(CLI::App& sub, std::string& executor, SlurmOptions& slurm, bool allowNoWait) {
  sub.add_option("--executor", executor, "where the runs execute: local (this machine, --jobs at a time) or slurm "
                                         "(one job array; --jobs = the array's parallelism %P)")
      ->capture_default_str();
  sub.add_option("--partition", slurm.partition, "slurm: sbatch --partition (default: the cluster's default)");
  sub.add_option("--account", slurm.account, "slurm: sbatch --account");
  sub.add_option("--time-limit", slurm.timeLimit, "slurm: time limit per task (sbatch --time, [D-]HH:MM:SS or minutes)")
      ->capture_default_str();
  sub.add_option("--cpus-per-task", slurm.cpusPerTask, "slurm: cores per task (a lock-step run keeps about one busy)")
      ->capture_default_str();
  sub.add_option("--sbatch-arg", slurm.extraArgs, "slurm: extra sbatch argument, as one word (repeat: --sbatch-arg=--qos=low)")
      ->allow_extra_args(false);
  sub.add_option("--poll", slurm.poll_s, "slurm: squeue period while waiting [s]")->capture_default_str();
  if (allowNoWait) {
    sub.add_flag("--no-wait", [&slurm](std::int64_t) { slurm.wait = false; },
                 "slurm: submit and return; gather later with `adcs-bench campaign collect DIR`");
  }
}

}  // namespace adcs::bench::campaign
