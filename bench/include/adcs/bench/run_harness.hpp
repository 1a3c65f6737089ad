#pragma once
// `adcs-bench run`: runs a scenario end to end (issue 6). Starts adcs-plantd and adcs-fsw on one bus
// (children never outlive the harness: PR_SET_PDEATHSIG + own process groups), shows progress on a
// terminal, stops cleanly on SIGINT/SIGTERM (SIGTERM to the plant first so truth.csv and bus.log are
// flushed, then the flight software), fails the run with the exit status and last log lines of a child
// that dies, and writes metrics.json. The run directory: scenario.toml (the scenario as run),
// truth.csv, bus.log, plantd.log, fsw.log, plantd.json, fsw.json, metrics.json.
#include <optional>
#include <string>
#include <vector>

namespace adcs::bench {

struct RunOptions {
  std::string scenario;
  std::string bus = "auto";
  std::string clock = "lockstep";
  std::string outDir;                 // default runs/<scenario>-<UTC time>
  std::optional<double> duration_s;   // override [run] duration_s
  std::string plantdPath;             // default: next to adcs-bench
  std::string fswPath;
  std::vector<std::string> plantdArgs;  // extra arguments (tests)
  std::vector<std::string> fswArgs;
  bool quiet = false;
  double childGrace_s = 5.0;
  // --attach: record an already running adcs-plantd + adcs-fsw instead of starting them
  // (run_attach.hpp; docs/running.md "Attaching to running processes").
  bool attach = false;
  std::string truthPath;      // the plant's truth.csv (default PLANT_RUN/truth.csv)
  std::string plantRunDir;    // where the plant writes truth.csv / plantd.json (and fsw.json, if there)
  double idleTimeout_s = 5.0; // attach: the run ended when the bus is silent this long after a SYNC
  double attachWait_s = 60.0; // attach: fail when no SYNC appears within this long
};

// Returns the process exit code: 0 the run completed, 1 the run failed (a child died, a lock-step
// timeout, ...), 2 bad command line or scenario, 130 interrupted (files still flushed, metrics written).
int runScenario(const RunOptions& o);

// The bus a run will use: `auto` -> socketcan:vcan0 when the host has it, else a UDP fallback block
// whose 16 ports are all free (so concurrent runs never share a bus), announced on stderr.
std::string resolveRunBus(const std::string& uri, std::string& note);

}  // namespace adcs::bench
