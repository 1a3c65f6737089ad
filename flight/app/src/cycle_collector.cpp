#include "adcs/fsw/cycle_collector.hpp"

namespace adcs::fsw {

std::optional<ClosedCycle> CycleCollector::onSync(std::uint8_t counter, std::int64_t now_ns) {
  std::optional<ClosedCycle> previous;
  if (open_) {
    ++counters_.overrun;
    previous = finish(true);
  }
  open_ = true;
  counter_ = counter;
  syncTime_ns_ = now_ns;
  received_ = 0;
  return previous;
}

bool CycleCollector::onPdo(unsigned pdo, std::uint8_t counter) {
  if (pdo >= 32u) return false;
  const std::uint32_t bit = 1u << pdo;
  if (!open_ || counter != counter_) {
    ++counters_.stalePdos;
    return false;
  }
  if ((received_ & bit) != 0u) {
    ++counters_.duplicatePdos;
    return false;
  }
  received_ |= bit;
  return true;
}

bool CycleCollector::due(std::int64_t now_ns) const {
  if (!open_) return false;
  if ((received_ & expected_) == expected_) return true;
  return now_ns - syncTime_ns_ >= deadline_ns_;
}

std::optional<std::int64_t> CycleCollector::deadline_ns() const {
  if (!open_) return std::nullopt;
  return syncTime_ns_ + deadline_ns_;
}

std::optional<ClosedCycle> CycleCollector::close(std::int64_t now_ns) {
  if (!due(now_ns)) return std::nullopt;
  return finish((received_ & expected_) != expected_);
}

ClosedCycle CycleCollector::finish(bool atDeadline) {
  ClosedCycle c;
  c.syncCounter = counter_;
  c.cycleIndex = index_++;
  c.receivedMask = received_ & expected_;
  c.missingMask = expected_ & ~received_;
  c.atDeadline = atDeadline && c.missingMask != 0u;
  ++counters_.cycles;
  if (c.missingMask == 0u) {
    ++counters_.complete;
  } else {
    ++counters_.deadlineClosed;
  }
  open_ = false;
  received_ = 0;
  return c;
}

}  // namespace adcs::fsw
