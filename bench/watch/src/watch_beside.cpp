#include "adcs/bench/watch/watch_beside.hpp"

#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <thread>

namespace adcs::bench::watch {
namespace fs = std::filesystem;

tl::expected<ChildProcess, std::string> startWatchBeside(const WatchBeside& w, std::string& url) {
  const fs::path ready = w.runDir / "watch.url";
  std::error_code ec;
  fs::remove(ready, ec);
  const std::vector<std::string> argv{w.benchExe, "watch", "--bus", w.bus, "--http", w.http,
                                      "--truth", (w.runDir / "truth.csv").string(), "--frame", w.frame,
                                      "--ready-file", ready.string()};
  auto child = ChildProcess::spawn("adcs-bench watch", argv, (w.runDir / "watch.log").string());
  if (!child) return tl::make_unexpected(child.error());
  // Listening within 10 s (it opens the bus and binds the port: milliseconds), else its log says why.
  for (int i = 0; i < 1000; ++i) {
    if (auto st = child->poll()) {
      const auto lines = child->lastLogLines(3);
      return tl::make_unexpected(fmt::format("--watch: adcs-bench watch ended ({}): {}", st->describe(),
                                             lines.empty() ? std::string("no output") : lines.back()));
    }
    std::ifstream in(ready);
    if (in && std::getline(in, url) && !url.empty()) return std::move(*child);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  child->stop(std::chrono::milliseconds(2000));
  return tl::make_unexpected(fmt::format("--watch: adcs-bench watch did not start listening within 10 s (see {})",
                                         (w.runDir / "watch.log").string()));
}

}  // namespace adcs::bench::watch
