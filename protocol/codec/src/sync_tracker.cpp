// SYNC counter bookkeeping (CiA 301 synchronous counter, overflow value 240).
#include "adcs/protocol/sync_tracker.hpp"

namespace adcs::protocol {

std::string_view toString(SyncEvent e) {
  switch (e) {
    case SyncEvent::First: return "first";
    case SyncEvent::InSequence: return "in_sequence";
    case SyncEvent::Repeated: return "repeated";
    case SyncEvent::Skipped: return "skipped";
    case SyncEvent::Stale: return "stale";
    case SyncEvent::Invalid: return "invalid";
  }
  return "unknown";
}

std::string_view toString(FrameCounterCheck e) {
  switch (e) {
    case FrameCounterCheck::Current: return "current";
    case FrameCounterCheck::Stale: return "stale";
    case FrameCounterCheck::Future: return "future";
    case FrameCounterCheck::Invalid: return "invalid";
  }
  return "unknown";
}

SyncCheck SyncTracker::onSync(std::uint8_t counter) {
  if (!isValidSyncCounter(counter)) return {SyncEvent::Invalid, 0};
  if (!current_) {
    current_ = counter;
    return {SyncEvent::First, 0};
  }
  const int d = syncDistance(*current_, counter);
  if (d == 0) return {SyncEvent::Repeated, 0};
  if (d >= kSkipWindow) return {SyncEvent::Stale, 0};  // backwards (or absurd jump): keep our position
  current_ = counter;
  if (d == 1) return {SyncEvent::InSequence, 0};
  return {SyncEvent::Skipped, d - 1};
}

FrameCounterCheck checkFrameCounter(std::uint8_t frameCounter, std::uint8_t currentSync) {
  if (!isValidSyncCounter(frameCounter) || !isValidSyncCounter(currentSync)) return FrameCounterCheck::Invalid;
  const int ahead = syncDistance(currentSync, frameCounter);
  if (ahead == 0) return FrameCounterCheck::Current;
  // Behind the current SYNC by up to half the ring = a late frame of an earlier cycle.
  if (ahead >= SyncTracker::kSkipWindow) return FrameCounterCheck::Stale;
  return FrameCounterCheck::Future;
}

}  // namespace adcs::protocol
