#pragma once
// `adcs-bench run ... --watch [ADDR]`: the harness starts `adcs-bench watch` as one more child beside
// adcs-plantd and adcs-fsw (its own process: the page's work never runs in the harness), on the run's
// bus, with the run's truth.csv, and waits until it listens, so the page sees the run from its first
// SYNC. Its log is RUN_DIR/watch.log; the harness stops it after the plant and the flight software.
#include <filesystem>
#include <string>

#include <tl/expected.hpp>

#include "adcs/bench/child_process.hpp"

namespace adcs::bench::watch {

struct WatchBeside {
  std::string benchExe;   // this adcs-bench
  std::string bus;        // the run's resolved bus URI
  std::string http;       // HOST:PORT (or PORT) given to --watch
  std::filesystem::path runDir;
  std::string frame;      // jnanam or pegasus
};

// Starts the watch and returns it once it listens (its URL is in `url`), or a one-line error.
tl::expected<ChildProcess, std::string> startWatchBeside(const WatchBeside& w, std::string& url);

}  // namespace adcs::bench::watch
