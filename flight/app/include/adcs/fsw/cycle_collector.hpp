#pragma once
// The SYNC-driven executive's bookkeeping for one control cycle (ARCHITECTURE.md "Time", CANopen CiA 301
// synchronous operation): SYNC k opens cycle k; the sensor PDOs that carry counter k are collected; the
// cycle is due when all expected PDOs are in or when the deadline after SYNC has passed. PDOs carrying
// another counter are stale: counted and dropped, never used for cycle k. A PDO that did not arrive by
// the deadline is marked missing, so flight core sees it as invalid for this cycle and never silently
// reuses an older value. No bus, no clock: the caller passes times in, which keeps it testable.
#include <cstdint>
#include <optional>

namespace adcs::fsw {

struct CycleCounters {
  std::uint64_t cycles = 0;          // cycles stepped
  std::uint64_t complete = 0;        // stepped with every expected PDO in
  std::uint64_t deadlineClosed = 0;  // stepped at the deadline with PDOs missing
  std::uint64_t overrun = 0;         // a new SYNC came before the previous cycle was stepped
  std::uint64_t stalePdos = 0;       // sensor PDOs with a counter other than the open cycle's
  std::uint64_t duplicatePdos = 0;   // the same PDO twice in one cycle (first one kept)
};

struct ClosedCycle {
  std::uint8_t syncCounter = 0;
  std::uint64_t cycleIndex = 0;      // cycles since start (monotonic, does not wrap)
  std::uint32_t receivedMask = 0;
  std::uint32_t missingMask = 0;
  bool atDeadline = false;
};

class CycleCollector {
 public:
  // expectedMask: bit i set = sensor PDO i is expected every cycle. deadline_ns: wall time after SYNC.
  CycleCollector(std::uint32_t expectedMask, std::int64_t deadline_ns)
      : expected_(expectedMask), deadline_ns_(deadline_ns) {}

  void setExpectedMask(std::uint32_t mask) { expected_ = mask; }
  std::uint32_t expectedMask() const { return expected_; }

  // SYNC k arrived at now_ns. If the previous cycle was still open (not stepped) it is returned closed
  // with what it had (an overrun) so the caller can still step it; then cycle k opens.
  std::optional<ClosedCycle> onSync(std::uint8_t counter, std::int64_t now_ns);
  // A sensor PDO with bit index `pdo` carrying SYNC counter `counter`. Returns true if accepted.
  bool onPdo(unsigned pdo, std::uint8_t counter);
  // True when the open cycle has every expected PDO or its deadline has passed.
  bool due(std::int64_t now_ns) const;
  // Wall time at which the open cycle becomes due regardless of PDOs (nullopt when none is open).
  std::optional<std::int64_t> deadline_ns() const;
  // Closes the open cycle (call when due()).
  std::optional<ClosedCycle> close(std::int64_t now_ns);
  bool open() const { return open_; }
  std::uint8_t counter() const { return counter_; }
  const CycleCounters& counters() const { return counters_; }

 private:
  ClosedCycle finish(bool atDeadline);

  std::uint32_t expected_;
  std::int64_t deadline_ns_;
  bool open_ = false;
  std::uint8_t counter_ = 0;
  std::uint64_t index_ = 0;
  std::int64_t syncTime_ns_ = 0;
  std::uint32_t received_ = 0;
  CycleCounters counters_{};
};

}  // namespace adcs::fsw
