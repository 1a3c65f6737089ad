#include "adcs/bench/watch/sync_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/schedule.hpp"

namespace adcs::bench::watch {
namespace p = adcs::protocol;

SyncMonitor::SyncMonitor() {
  for (const auto& s : p::icdSchedule()) {
    if (!s.sporadic && s.rate_Hz == 10.0 && s.cobId != p::cob::kSync) expected_.push_back(s.cobId);
  }
  seen_.assign(expected_.size(), false);
}

std::size_t SyncMonitor::slotOf(std::uint32_t cobId) const {
  const auto it = std::find(expected_.begin(), expected_.end(), cobId);
  return it == expected_.end() ? expected_.size() : static_cast<std::size_t>(it - expected_.begin());
}

void SyncMonitor::closeCycle() {
  if (!cycleOpen_) return;
  for (std::size_t i = 0; i < expected_.size(); ++i) {
    if (!seen_[i]) {
      ++stats_.missing[expected_[i]];
      ++stats_.missingTotal;
    }
  }
}

bool SyncMonitor::onSync(std::uint8_t counter, std::int64_t t_ns) {
  ++stats_.syncs;
  const bool first = !tracker_.current().has_value();
  const p::SyncCheck check = tracker_.onSync(counter);
  if (lastSync_ns_) {
    const double dt_ms = static_cast<double>(t_ns - *lastSync_ns_) * 1e-6;
    periods_ms_.push_back(dt_ms);
    if (periods_ms_.size() > kPeriodWindow) periods_ms_.pop_front();
    stats_.periodMaxEver_ms = std::max(stats_.periodMaxEver_ms, dt_ms);
  }
  lastSync_ns_ = t_ns;
  bool opened = false;
  switch (check.event) {
    case p::SyncEvent::First: opened = true; break;
    case p::SyncEvent::InSequence: ++stats_.inSequence; opened = true; break;
    case p::SyncEvent::Repeated: ++stats_.repeated; break;
    case p::SyncEvent::Skipped:
      ++stats_.skipped;
      stats_.lostSyncs += static_cast<std::uint64_t>(check.missed);
      opened = true;
      break;
    case p::SyncEvent::Stale: ++stats_.stale; break;
    case p::SyncEvent::Invalid: ++stats_.invalid; break;
  }
  if (!opened) return false;
  closeCycle();
  if (!first) stats_.cycles += 1 + static_cast<std::uint64_t>(check.missed);
  stats_.busTime_s = static_cast<double>(stats_.cycles) * static_cast<double>(p::kControlPeriod_ns) * 1e-9;
  stats_.lastCounter = counter;
  std::fill(seen_.begin(), seen_.end(), false);
  cycleOpen_ = true;
  return true;
}

void SyncMonitor::onCountedFrame(std::uint32_t cobId, std::uint8_t counter) {
  const auto current = tracker_.current();
  if (!current) return;  // before the first SYNC nothing can be judged
  switch (p::checkFrameCounter(counter, *current)) {
    case p::FrameCounterCheck::Current:
      if (const std::size_t i = slotOf(cobId); i < seen_.size()) seen_[i] = true;
      break;
    case p::FrameCounterCheck::Stale:
      ++stats_.late[cobId];
      ++stats_.lateTotal;
      break;
    case p::FrameCounterCheck::Future:
    case p::FrameCounterCheck::Invalid:
      ++stats_.future[cobId];
      ++stats_.futureTotal;
      break;
  }
}

void SyncMonitor::onUncountedFrame(std::uint32_t cobId) {
  if (const std::size_t i = slotOf(cobId); i < seen_.size()) seen_[i] = true;
}

SyncStats SyncMonitor::stats() const {
  SyncStats s = stats_;
  s.periodSamples = periods_ms_.size();
  if (!periods_ms_.empty()) {
    double sum = 0.0, lo = periods_ms_.front(), hi = periods_ms_.front();
    for (double v : periods_ms_) {
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double mean = sum / static_cast<double>(periods_ms_.size());
    double var = 0.0;
    for (double v : periods_ms_) var += (v - mean) * (v - mean);
    s.periodMean_ms = mean;
    s.periodJitter_ms = std::sqrt(var / static_cast<double>(periods_ms_.size()));
    s.periodMin_ms = lo;
    s.periodMax_ms = hi;
  }
  return s;
}

}  // namespace adcs::bench::watch
