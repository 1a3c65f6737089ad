#pragma once
// `adcs-bench conformance --target fsw|plant --bus URI [--junit FILE]`: registers the subcommand on an
// adcs-bench CLI11 app; after parsing, `run()` runs it when `sub->parsed()`.
#include <functional>

#include <CLI/CLI.hpp>

namespace adcs::bench::conformance {

struct ConformanceCommand {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
ConformanceCommand addConformanceCommand(CLI::App& app);

}  // namespace adcs::bench::conformance
