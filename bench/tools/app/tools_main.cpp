// adcs-bench-tools: a stand-alone host of the analysis subcommands of adcs-bench (issue 7) until the lead
// registers them in the adcs-bench main; same subcommands, same options.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "adcs/bench/tools/subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"adcs-bench-tools: analysis tools of adcs-hil (metrics, report, busload)"};
  app.require_subcommand(1);
  adcs::bench::tools::registerToolSubcommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (auto rc = adcs::bench::tools::runToolSubcommands(app)) return *rc;
  return 2;
}
