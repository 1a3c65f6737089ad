#pragma once
// `adcs-bench campaign` and `adcs-bench tune` as CLI11 subcommands (one source file per tool:
// campaign_tool.cpp, tune_tool.cpp). The adcs-bench main registers them, parses, then:
//   if (auto rc = adcs::bench::campaign::runCampaignSubcommands(app)) return *rc;
#include <functional>
#include <optional>

#include <CLI/CLI.hpp>

#include "adcs/bench/campaign/executor.hpp"

namespace adcs::bench::campaign {

void registerCampaignSubcommands(CLI::App& app);
std::optional<int> runCampaignSubcommands(const CLI::App& app);

// One per tool source file: adds the subcommand, returns what runs it after parsing.
std::function<int()> addCampaignCommand(CLI::App& app, CLI::App*& sub);
std::function<int()> addTuneCommand(CLI::App& app, CLI::App*& sub);

// --executor local|slurm and the Slurm options (--partition, --account, --time-limit, --sbatch-arg,
// --cpus-per-task, --poll; --no-wait when allowNoWait), shared by campaign and tune (executor_tool.cpp).
void addExecutorOptions(CLI::App& sub, std::string& executor, SlurmOptions& slurm, bool allowNoWait);

}  // namespace adcs::bench::campaign
