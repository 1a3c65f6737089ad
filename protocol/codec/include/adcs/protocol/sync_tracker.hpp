#pragma once
// SYNC counter bookkeeping (CiA 301 synchronous counter 1..240, wrapping to 1). Pure: no clocks.
//
// SyncTracker::onSync() classifies each received SYNC counter against the previous one;
// checkFrameCounter() classifies the counter a sensor/actuator frame carries against the current SYNC.
#include <cstdint>
#include <optional>
#include <string_view>

#include "adcs/protocol/messages.hpp"

namespace adcs::protocol {

// Next counter after c (240 -> 1).
constexpr std::uint8_t nextSyncCounter(std::uint8_t c) {
  return c >= kSyncCounterMax ? std::uint8_t{1} : static_cast<std::uint8_t>(c + 1);
}
constexpr bool isValidSyncCounter(std::uint8_t c) { return c >= 1 && c <= kSyncCounterMax; }
// Forward distance from a to b on the 1..240 ring (0 when equal, 1..239 otherwise).
constexpr int syncDistance(std::uint8_t from, std::uint8_t to) {
  const int d = (static_cast<int>(to) - static_cast<int>(from)) % kSyncCounterMax;
  return d < 0 ? d + kSyncCounterMax : d;
}

enum class SyncEvent : std::uint8_t {
  First,       // first SYNC seen (or first after reset())
  InSequence,  // previous + 1 (with wrap)
  Repeated,    // same counter again: duplicate SYNC
  Skipped,     // jumped forward: `missed` SYNCs were lost (1..kSkipWindow-1)
  Stale,       // went backwards (or jumped further than kSkipWindow): old/replayed SYNC; not adopted
  Invalid,     // 0 or > 240
};
std::string_view toString(SyncEvent e);

struct SyncCheck {
  SyncEvent event = SyncEvent::First;
  int missed = 0;  // number of lost SYNCs for Skipped, else 0
  friend bool operator==(const SyncCheck&, const SyncCheck&) = default;
};

class SyncTracker {
 public:
  // A forward jump of 1..kSkipWindow-1 counters counts as "skipped"; anything else going "forward" by
  // more is treated as stale (half the ring: beyond that a lost-SYNC story is less likely than an old frame).
  static constexpr int kSkipWindow = kSyncCounterMax / 2;

  SyncCheck onSync(std::uint8_t counter);
  std::optional<std::uint8_t> current() const { return current_; }
  void reset() { current_.reset(); }

 private:
  std::optional<std::uint8_t> current_;
};

enum class FrameCounterCheck : std::uint8_t {
  Current,  // carries the current SYNC counter
  Stale,    // an earlier cycle's counter (late frame)
  Future,   // a counter not yet sent (from a desynchronised node)
  Invalid,  // 0 or > 240
};
std::string_view toString(FrameCounterCheck e);
// Compare a frame's counter with the current SYNC counter (same window rule as SyncTracker).
FrameCounterCheck checkFrameCounter(std::uint8_t frameCounter, std::uint8_t currentSync);

}  // namespace adcs::protocol
