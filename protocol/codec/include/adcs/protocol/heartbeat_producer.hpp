#pragma once
// CiA 301 heartbeat producer (docs/icd.md "Nodes", "Heartbeat timing"): its own timer, period = OD 0x1017
// (producer heartbeat time, ms; 0 = off), running in Pre-operational, Operational and Stopped alike and
// independent of SYNC. The boot-up message is the node's business (sent once on entering
// Pre-operational); the producer only says when the next heartbeat is due.
//
// Clock-free like the rest of the codec: the caller passes the time of its time base in ns (adcs-fsw:
// CLOCK_MONOTONIC scaled by K in real time and scaled time, bus time in lock-step; adcs-plantd: its bus
// time, which real time / scaled pacing ties to CLOCK_MONOTONIC).
#include <cstdint>
#include <optional>

namespace adcs::protocol {

class HeartbeatProducer {
 public:
  explicit HeartbeatProducer(std::uint16_t period_ms = 1000) : period_ms_(period_ms) {}

  std::uint16_t period_ms() const { return period_ms_; }
  // A new 0x1017 value takes effect at once: the next heartbeat one new period after now; 0 stops it.
  void setPeriod_ms(std::uint16_t ms, std::int64_t now_ns) {
    period_ms_ = ms;
    restart(now_ns);
  }
  // The boot-up (or any reference event) was sent at now: the first heartbeat one period later.
  void restart(std::int64_t now_ns) { next_ns_ = period_ms_ == 0 ? std::nullopt : std::optional(now_ns + period_ns()); }
  // The next heartbeat at exactly this time (lock-step: the first SYNC's bus time).
  void startAt(std::int64_t due_ns) { next_ns_ = period_ms_ == 0 ? std::nullopt : std::optional(due_ns); }
  // Stops the timer until restart() / startAt() (e.g. a lock-step node before bus time exists).
  void halt() { next_ns_.reset(); }
  bool running() const { return next_ns_.has_value(); }

  // True when a heartbeat is due at now; the timer then advances by one period on its own grid (no drift
  // from late polls), or to now + period after a stall longer than a period (no burst of heartbeats).
  bool due(std::int64_t now_ns) {
    if (!next_ns_ || now_ns < *next_ns_) return false;
    *next_ns_ += period_ns();
    if (*next_ns_ <= now_ns) *next_ns_ = now_ns + period_ns();
    return true;
  }
  // When the next heartbeat is due (nullopt: off or halted).
  std::optional<std::int64_t> next_ns() const { return next_ns_; }

 private:
  std::int64_t period_ns() const { return static_cast<std::int64_t>(period_ms_) * 1'000'000; }
  std::uint16_t period_ms_;
  std::optional<std::int64_t> next_ns_;
};

}  // namespace adcs::protocol
