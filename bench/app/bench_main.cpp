// adcs-bench: black-box tools over the bus (issue 6). Subcommands:
//   run SCENARIO.toml [--bus URI] [--clock C] [--out DIR]   run a scenario end to end
//   metrics DIR                                              recompute DIR/metrics.json from its files
//   report DIR                                               summary of a run directory (text + index.html)
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "adcs/bench/run_harness.hpp"
#include "adcs/bench/run_metrics.hpp"
#include "adcs/daemon/run_config.hpp"
#include "report.hpp"

int main(int argc, char** argv) {
  namespace b = adcs::bench;
  CLI::App app{"adcs-bench: run harness and black-box tools of adcs-hil"};
  app.require_subcommand(1);

  b::RunOptions ro;
  double duration = 0.0;
  auto* run = app.add_subcommand("run", "run a scenario end to end: starts adcs-plantd and adcs-fsw on one bus, "
                                        "writes the run directory (truth.csv, bus.log, metrics.json, logs)");
  run->add_option("scenario", ro.scenario, "scenario file (config/scenarios/*.toml)")->required();
  run->add_option("--bus", ro.bus, "socketcan:IFACE, udp[:PORT] or auto (vcan0 if present, else UDP fallback)")
      ->capture_default_str();
  run->add_option("--clock", ro.clock, "realtime, scaled:K or lockstep")->capture_default_str();
  run->add_option("--out", ro.outDir, "run directory (default runs/<scenario>-<UTC time>)");
  run->add_option("--duration", duration, "override the scenario's duration [s of sim time]");
  run->add_option("--plantd", ro.plantdPath, "adcs-plantd executable (default: next to adcs-bench)");
  run->add_option("--fsw", ro.fswPath, "adcs-fsw executable (default: next to adcs-bench)");
  run->add_flag("--quiet", ro.quiet, "no progress line and no summary");

  std::string dir;
  auto* metrics = app.add_subcommand("metrics", "recompute DIR/metrics.json from DIR's scenario.toml, truth.csv, bus.log");
  metrics->add_option("dir", dir, "run directory")->required();
  auto* report = app.add_subcommand("report", "summarise a run directory: prints the metrics, writes DIR/index.html");
  report->add_option("dir", dir, "run directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_name() == "CallForHelp") return app.exit(e);
    std::fprintf(stderr, "adcs-bench: %s (see --help)\n", e.what());
    return 2;
  }
  if (run->parsed()) {
    if (duration != 0.0) ro.duration_s = duration;
    return b::runScenario(ro);
  }
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    std::fprintf(stderr, "adcs-bench: %s is not a run directory\n", dir.c_str());
    return 2;
  }
  if (metrics->parsed()) {
    auto tables = adcs::daemon::loadScenarioTables(fs::path(dir) / "scenario.toml");
    if (!tables) {
      std::fprintf(stderr, "adcs-bench: %s\n", tables.error().message.c_str());
      return 2;
    }
    b::RunInfo info;
    info.scenario = tables->run.name;
    auto r = b::writeRunMetrics(dir, *tables, info);
    if (!r) {
      std::fprintf(stderr, "adcs-bench: %s\n", r.error().c_str());
      return 1;
    }
    std::fputs(r->json.c_str(), stdout);
    return 0;
  }
  return b::writeReport(dir);
}
