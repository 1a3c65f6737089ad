#include "adcs/bench/campaign/subcommands.hpp"

#include <map>
#include <utility>
#include <vector>

namespace adcs::bench::campaign {
namespace {
using Registry = std::vector<std::pair<CLI::App*, std::function<int()>>>;
std::map<const CLI::App*, Registry>& registries() {
  static std::map<const CLI::App*, Registry> r;
  return r;
}
}  // namespace

void registerCampaignSubcommands(CLI::App& app) {
  Registry& reg = registries()[&app];
  CLI::App* sub = nullptr;
  auto run = addCampaignCommand(app, sub);
  reg.emplace_back(sub, std::move(run));
  run = addTuneCommand(app, sub);
  reg.emplace_back(sub, std::move(run));
}

std::optional<int> runCampaignSubcommands(const CLI::App& app) {
  const auto it = registries().find(&app);
  if (it == registries().end()) return std::nullopt;
  for (const auto& [sub, run] : it->second) {
    if (sub->parsed()) return run();
  }
  return std::nullopt;
}

}  // namespace adcs::bench::campaign
