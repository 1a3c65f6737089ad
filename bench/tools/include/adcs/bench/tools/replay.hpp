#pragma once
// `adcs-bench replay bus.log --bus URI`: plays the plant's side of a recorded run to a flight software and
// compares its answers with the recorded ones: a regression check that needs no plant.
//
// The log is split by node: frames the ADCS node (0x10) produces (0x190/0x290/0x390/0x490 telemetry,
// 0x1D0 fault counters, 0x213 magnetorquer command, 0x590 SDO responses, 0x090 EMCY, 0x710 heartbeat) are
// the expected answers; every other frame (SYNC, TIME, sensor PDOs, heartbeats of the other nodes, NMT, SDO
// requests) is played. Cycle k = the frames from SYNC k up to the next SYNC.
// Pacing: `answer` (default) sends cycle k's plant frames, then waits until the flight software has sent as
// many frames as the log holds for that cycle (or --timeout), as fast as it answers; `log` sends every
// played frame at its recorded time offset (canplayer timing) and collects whatever arrives in the cycle.
// The answers of a cycle are compared per COB-ID, in arrival order, ignored IDs removed (default: the
// ADCS heartbeat 0x710, whose phase follows the wall clock).
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/transport/bus.hpp"

namespace adcs::bench::tools {

struct LoggedFrame {
  std::int64_t timestamp_ns = 0;
  protocol::CanFrame frame;
};

struct ReplayCycle {
  std::vector<LoggedFrame> played;    // SYNC first
  std::vector<LoggedFrame> expected;  // the ADCS's frames of this cycle, in log order
};

bool isAdcsFrame(const protocol::CanFrame& f);

// SDO responses (0x590) and EMCY (0x090) echo no SYNC: the cycle they fall into depends on scheduling,
// so they are compared as one ordered sequence over the whole replay, not per cycle.
bool isAsyncAnswer(const protocol::CanFrame& f);

struct ReplayScript {
  std::vector<LoggedFrame> preamble;       // played frames before the first SYNC (NMT start, boot-up, ...)
  std::vector<ReplayCycle> cycles;         // expected: the cyclic answers only
  std::vector<LoggedFrame> asyncExpected;  // SDO responses and EMCY of the whole log, in order
};
tl::expected<ReplayScript, std::string> loadReplayScript(const std::string& logPath, const std::set<std::uint32_t>& ignore);

enum class ReplayPacing { Answer, Log };

struct ReplayOptions {
  ReplayPacing pacing = ReplayPacing::Answer;
  std::chrono::milliseconds timeout{500};   // per cycle, answer pacing
  std::set<std::uint32_t> ignore{0x710};
  std::size_t maxCycles = 0;                // 0 = all
  std::size_t maxReported = 10;             // mismatches listed in the summary
};

inline constexpr std::size_t kAsyncCycle = static_cast<std::size_t>(-1);  // Mismatch::cycle of the SDO/EMCY sequence

struct Mismatch {
  std::size_t cycle = 0;  // kAsyncCycle for the SDO/EMCY sequence
  std::string what;  // "0x213: expected 213#..., got 213#..." / "missing 290#..." / "extra 390#..."
};

struct ReplayResult {
  std::size_t cycles = 0;
  std::size_t matchingCycles = 0;
  std::size_t timeouts = 0;          // answer pacing: cycles whose answers did not all come in time
  std::uint64_t expectedFrames = 0;
  std::uint64_t receivedFrames = 0;
  std::map<std::uint32_t, std::uint64_t> mismatchesById;
  std::vector<Mismatch> mismatches;  // the first maxReported
  bool asyncMatch = true;            // the SDO/EMCY sequence is identical
  double wall_s = 0.0;
  bool ok() const { return cycles > 0 && matchingCycles == cycles && asyncMatch; }
};

// Runs the replay on `bus` (any transport; the flight software must be on the same bus).
ReplayResult runReplay(const ReplayScript& script, protocol::transport::Bus& bus, const ReplayOptions& o);
std::string formatReplay(const ReplayResult& r);

}  // namespace adcs::bench::tools
