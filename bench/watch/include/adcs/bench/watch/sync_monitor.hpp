#pragma once
// The SYNC cycle as a listener sees it (CiA 301 synchronous operation, docs/icd.md "Schedule"): SYNC
// period and jitter from the receive timestamps, counter events (protocol::SyncTracker), bus time, and
// late and missing synchronous PDOs. Pure: timestamps are values.
//
// Definitions (docs/bench.md "watch"):
//  - bus time = SYNC periods since the first SYNC seen x 100 ms, lost SYNCs (a counter that skipped)
//    included, so it follows the plant's cycle count as `metrics` does for bus.log;
//  - period and jitter: mean and standard deviation of the last 100 intervals between SYNC receive
//    timestamps (wall time: 100 ms in real time, far less in lock-step);
//  - late: a frame carrying an earlier cycle's SYNC counter (protocol::checkFrameCounter Stale);
//    future: a counter not sent yet;
//  - missing: a 10 Hz synchronous frame of the schedule that did not arrive within its cycle (between
//    its SYNC and the next); a late frame therefore also counts as missing in its own cycle. Cycles
//    the listener did not see open are not judged.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "adcs/protocol/sync_tracker.hpp"

namespace adcs::bench::watch {

struct SyncStats {
  std::uint64_t syncs = 0;
  std::uint64_t cycles = 0;              // bus-time cycles since the first SYNC
  double busTime_s = 0.0;
  std::optional<std::uint8_t> lastCounter;
  std::size_t periodSamples = 0;
  double periodMean_ms = 0.0, periodJitter_ms = 0.0, periodMin_ms = 0.0, periodMax_ms = 0.0;
  double periodMaxEver_ms = 0.0;
  std::uint64_t inSequence = 0, repeated = 0, skipped = 0, lostSyncs = 0, stale = 0, invalid = 0;
  std::map<std::uint32_t, std::uint64_t> late, future, missing;  // per COB-ID
  std::uint64_t lateTotal = 0, futureTotal = 0, missingTotal = 0;
};

class SyncMonitor {
 public:
  static constexpr std::size_t kPeriodWindow = 100;
  SyncMonitor();

  // A SYNC frame; returns true when it opened a new cycle (first, in sequence or after lost SYNCs).
  bool onSync(std::uint8_t counter, std::int64_t t_ns);
  // A frame carrying a SYNC counter (sensor PDOs, 0x213, ADCS telemetry).
  void onCountedFrame(std::uint32_t cobId, std::uint8_t counter);
  // A synchronous frame without a counter (0x190): it belongs to the cycle it arrives in.
  void onUncountedFrame(std::uint32_t cobId);
  SyncStats stats() const;
  std::uint64_t cycles() const { return stats_.cycles; }
  double busTime_s() const { return stats_.busTime_s; }
  bool started() const { return tracker_.current().has_value(); }

 private:
  void closeCycle();
  std::size_t slotOf(std::uint32_t cobId) const;

  protocol::SyncTracker tracker_;
  SyncStats stats_;
  std::optional<std::int64_t> lastSync_ns_;
  std::deque<double> periods_ms_;
  std::vector<std::uint32_t> expected_;   // the 10 Hz synchronous COB-IDs of the schedule
  std::vector<bool> seen_;                // per expected ID, in the open cycle
  bool cycleOpen_ = false;                // the open cycle's SYNC was seen
};

}  // namespace adcs::bench::watch
