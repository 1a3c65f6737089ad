#pragma once
// `adcs-bench watch`: registers the subcommand on an adcs-bench CLI11 app; after parsing, `run()` runs
// it when `sub->parsed()` (the pattern of bench/conformance).
#include <functional>

#include <CLI/CLI.hpp>

namespace adcs::bench::watch {

struct WatchCommand {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
WatchCommand addWatchCommand(CLI::App& app);

}  // namespace adcs::bench::watch
