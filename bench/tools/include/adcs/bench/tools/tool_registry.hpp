#pragma once
// The subcommands registered by registerToolSubcommands() and how to run each one after parsing.
#include <functional>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace adcs::bench::tools {

class ToolRegistry {
 public:
  void add(CLI::App* sub, std::function<int()> run) { tools_.emplace_back(sub, std::move(run)); }
  const std::vector<std::pair<CLI::App*, std::function<int()>>>& tools() const { return tools_; }

 private:
  std::vector<std::pair<CLI::App*, std::function<int()>>> tools_;
};

// One per tool source file.
void addMetricsCommand(CLI::App& app, ToolRegistry& reg);
void addReportCommand(CLI::App& app, ToolRegistry& reg);
void addBusloadCommand(CLI::App& app, ToolRegistry& reg);
void addReplayCommand(CLI::App& app, ToolRegistry& reg);
void addTimingCommand(CLI::App& app, ToolRegistry& reg);

}  // namespace adcs::bench::tools
