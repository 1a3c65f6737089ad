#pragma once
// `adcs-bench watch` (docs/bench.md "watch"): a passive listener on a bus or a replayed bus.log that
// serves a live page. runWatch() returns the exit status: 0 stopped by SIGINT/SIGTERM (or the replay
// ended with --exit-at-end), 1 a run-time failure, 2 a bad command line.
#include <cstdint>
#include <string>

namespace adcs::bench::watch {

struct WatchOptions {
  std::string bus;          // live bus URI, or empty with replay
  std::string replay;       // bus.log to replay
  double speed = 1.0;       // replay pace (0: as fast as possible)
  bool exitAtEnd = false;   // replay: exit once the log has been shown
  std::string http = "127.0.0.1:8080";  // HOST:PORT or PORT (port 0: any free port)
  std::string truth;        // the plant's truth.csv
  std::string frame = "jnanam";  // orbit frame of the nadir profile for the pointing error
  double bitrate_bps = 250'000;
  double heartbeatTimeout_s = 3.0;
  std::size_t history = 2048;    // rows per chart series
  double publish_Hz = 10.0;
  bool allowCommands = false;
  double commandTimeout_s = 1.0;
  std::string webDir;       // default: DATA/bench/watch/web (paths/data_dir.hpp)
  std::string libDir = "/usr/share/javascript/dygraphs";
  std::string readyFile;    // written (URL) once the bus is open and the server listens
  int receiveBuffer_B = 4 << 20;  // frame_source.hpp
  bool quiet = false;
};

int runWatch(const WatchOptions& o);

// "127.0.0.1:8080" / "8080" / "[::1]:8080" -> host, port; false for a malformed value.
bool parseHttpAddress(const std::string& text, std::string& host, std::uint16_t& port);
bool isLoopback(const std::string& host);

}  // namespace adcs::bench::watch
