#pragma once
// The analysis tools of adcs-bench (issue 7) as CLI11 subcommands. The adcs-bench main registers them
// next to its own `run`, parses, then asks runToolSubcommands() whether one of them was chosen:
//
//   CLI::App app{"adcs-bench"};
//   adcs::bench::tools::registerToolSubcommands(app);
//   ... app.parse(argc, argv) ...
//   if (auto rc = adcs::bench::tools::runToolSubcommands(app)) return *rc;
//
// Subcommands: metrics, report, busload (see each one's --help and docs/bench.md).
#include <optional>

#include <CLI/CLI.hpp>

namespace adcs::bench::tools {

void registerToolSubcommands(CLI::App& app);
// The exit status of the tool subcommand parsed on `app`, or nullopt when none of them was.
std::optional<int> runToolSubcommands(const CLI::App& app);

}  // namespace adcs::bench::tools
