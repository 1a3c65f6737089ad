#include "adcs/bench/tools/subcommands.hpp"

#include <map>

#include "adcs/bench/tools/tool_registry.hpp"

namespace adcs::bench::tools {
namespace {
// Keyed by the app so that several apps (tests) can each register the tools once.
std::map<const CLI::App*, ToolRegistry>& registries() {
  static std::map<const CLI::App*, ToolRegistry> r;
  return r;
}
}  // namespace

void registerToolSubcommands(CLI::App& app) {
  ToolRegistry& reg = registries()[&app];
  addMetricsCommand(app, reg);
  addReportCommand(app, reg);
  addBusloadCommand(app, reg);
  addReplayCommand(app, reg);
  addTimingCommand(app, reg);
}

std::optional<int> runToolSubcommands(const CLI::App& app) {
  const auto it = registries().find(&app);
  if (it == registries().end()) return std::nullopt;
  for (const auto& [sub, run] : it->second.tools()) {
    if (sub->parsed()) return run();
  }
  return std::nullopt;
}

}  // namespace adcs::bench::tools
