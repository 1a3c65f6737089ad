#include "adcs/bench/watch/frame_rates.hpp"

#include <fmt/format.h>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/schedule.hpp"

namespace adcs::bench::watch {
namespace p = adcs::protocol;

namespace {
constexpr double kPeriod_s = static_cast<double>(p::kControlPeriod_ns) * 1e-9;
}

FrameRates::FrameRates() : cycleCounts_(kBusWindowCycles), cycleAt_(kBusWindowCycles, UINT64_MAX) {
  // The schedule's COB-IDs are listed from the start, so a frame that never comes shows as 0 Hz
  // against its schedule rate instead of being absent from the table.
  for (const auto& s : p::icdSchedule()) {
    Entry e;
    e.r.key = s.cobId;
    e.r.name = std::string(p::messageName(s.cobId));
    e.r.schedule_Hz = s.rate_Hz;
    e.r.sporadic = s.sporadic;
    e.r.dlc = s.dlc;
    index_.emplace(s.cobId, entries_.size());
    entries_.push_back(std::move(e));
  }
}

std::uint32_t FrameRates::keyOf(const p::CanFrame& f) {
  if (f.error) return kErrorKey;
  if (f.extended) return 0x8000'0000u | f.id;
  return f.id;
}

std::size_t FrameRates::indexOf(const p::CanFrame& f) {
  const std::uint32_t key = keyOf(f);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  Entry e;
  e.r.key = key;
  if (f.error) {
    e.r.name = "error frame";
  } else if (f.extended) {
    e.r.name = "extended (not in the ICD)";
  } else {
    const auto n = p::messageName(f.id);
    e.r.name = n.empty() ? "unknown" : std::string(n);
  }
  index_.emplace(key, entries_.size());
  entries_.push_back(std::move(e));
  return entries_.size() - 1;
}

void FrameRates::onFrame(const p::CanFrame& f, bool decodeError) {
  Entry& e = entries_[indexOf(f)];
  ++e.r.frames;
  e.r.dlc = f.dlc;
  ++total_;
  if (decodeError) {
    ++e.r.decodeErrors;
    ++decodeErrors_;
  }
}

void FrameRates::onCycle(std::uint64_t cycles) {
  cycle_ = cycles;
  haveCycle_ = true;
  const std::size_t slot = cycles % kBusWindowCycles;
  auto& counts = cycleCounts_[slot];
  counts.resize(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) counts[i] = entries_[i].r.frames;
  cycleAt_[slot] = cycles;
}

std::vector<IdRates> FrameRates::rates(std::int64_t now_ns, double bitrate_bps) {
  // Bus-time window: from the oldest ring slot still holding its cycle to the start of this cycle.
  const std::vector<std::uint64_t>* newest = nullptr;
  const std::vector<std::uint64_t>* oldest = nullptr;
  double span_s = 0.0;
  if (haveCycle_) {
    newest = &cycleCounts_[cycle_ % kBusWindowCycles];
    const std::uint64_t back = cycle_ >= kBusWindowCycles - 1 ? cycle_ - (kBusWindowCycles - 1) : 0;
    for (std::uint64_t c = back; c < cycle_; ++c) {
      if (cycleAt_[c % kBusWindowCycles] == c) {
        oldest = &cycleCounts_[c % kBusWindowCycles];
        span_s = static_cast<double>(cycle_ - c) * kPeriod_s;
        break;
      }
    }
  }
  const bool wallDue = wallSample_ns_ == 0 || now_ns - wallSample_ns_ >= 1'000'000'000;
  const double wallSpan_s = static_cast<double>(now_ns - wallSample_ns_) * 1e-9;
  std::vector<IdRates> out;
  out.reserve(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (oldest != nullptr && span_s > 0.0) {
      const auto at = [i](const std::vector<std::uint64_t>* v) { return i < v->size() ? (*v)[i] : 0; };
      e.r.rate_Hz = static_cast<double>(at(newest) - at(oldest)) / span_s;
    }
    if (wallDue) {
      if (wallSample_ns_ != 0 && wallSpan_s > 0.0) {
        e.r.wallRate_Hz = static_cast<double>(e.r.frames - e.lastWallCount) / wallSpan_s;
      }
      e.lastWallCount = e.r.frames;
    }
    const bool data = e.r.key != kErrorKey;
    e.r.load = data && bitrate_bps > 0.0
                   ? e.r.rate_Hz * static_cast<double>(p::worstCaseFrameBits(e.r.dlc > 8 ? 8 : e.r.dlc)) / bitrate_bps
                   : 0.0;
    out.push_back(e.r);
  }
  if (wallDue) wallSample_ns_ = now_ns;
  lastWall_ns_ = now_ns;
  return out;
}

}  // namespace adcs::bench::watch
