#pragma once
// Wall-time and bus-time watchdogs of adcs-fsw (issue 6). They live only in the process, never in
// flight/core (ARCHITECTURE.md "Time"). The caller passes times in.
//  - SyncWatchdog: two stages on wall time. SYNC not seen for N1 expected periods -> the executive
//    commands the magnetorquers off; for N2 > N1 periods -> EMCY and Stand-by requested. Each stage
//    trips once per silence and re-arms on the next SYNC. In lock-step the plant may be paused, so both
//    stages are relaxed to one fixed wall time and the executive says so.
//  - HeartbeatMonitor: a sensor node's heartbeat (1 Hz) not seen for `timeout` of bus time -> that
//    node's sensors are invalid until its heartbeat returns. Bus time is the SYNC-derived time
//    (cycles x period), so lock-step runs are deterministic; in real time it tracks wall time.
#include <array>
#include <cstdint>
#include <optional>

namespace adcs::fsw {

class SyncWatchdog {
 public:
  // Two stages (docs/reliability.md "SYNC watchdog"): stage 1 ("silent") after coilsOff_ns without a
  // SYNC: the magnetorquers are commanded off, nothing else changes, and the next SYNC re-arms it; stage 2
  // ("lost") after lost_ns (>= coilsOff_ns): a real outage, EMCY and Stand-by. A single threshold cannot
  // serve both: issue 8 wants the coils off within 3 periods, and under 10 % random loss two or three
  // SYNCs in a row go missing every few hundred cycles, which must not cost the mode.
  struct Events {
    bool silent = false;  // transition into stage 1 this call
    bool lost = false;    // transition into stage 2 this call
  };
  SyncWatchdog(std::int64_t coilsOff_ns, std::int64_t lost_ns)
      : coilsOff_ns_(coilsOff_ns), lost_ns_(lost_ns < coilsOff_ns ? coilsOff_ns : lost_ns) {}
  void onSync(std::int64_t now_ns) {
    last_ns_ = now_ns;
    seen_ = true;
    silent_ = false;
    lost_ = false;
  }
  // Each transition is reported exactly once per silence (both in one call when the stages coincide).
  Events check(std::int64_t now_ns) {
    Events e;
    if (!seen_) return e;
    const std::int64_t quiet = now_ns - last_ns_;
    if (!silent_ && quiet > coilsOff_ns_) {
      silent_ = true;
      ++silences_;
      e.silent = true;
    }
    if (!lost_ && quiet > lost_ns_) {
      lost_ = true;
      ++trips_;
      e.lost = true;
    }
    return e;
  }
  bool silent() const { return silent_; }
  bool lost() const { return lost_; }
  std::uint64_t silences() const { return silences_; }
  std::uint64_t trips() const { return trips_; }
  std::int64_t coilsOffTimeout_ns() const { return coilsOff_ns_; }
  std::int64_t timeout_ns() const { return lost_ns_; }
  std::int64_t lastSync_ns() const { return last_ns_; }
  // Wall time of the next transition (nullopt when none is pending).
  std::optional<std::int64_t> nextCheck_ns() const {
    if (!seen_ || lost_) return std::nullopt;
    return last_ns_ + (silent_ ? lost_ns_ : coilsOff_ns_) + 1;
  }

 private:
  std::int64_t coilsOff_ns_;
  std::int64_t lost_ns_;
  std::int64_t last_ns_ = 0;
  bool seen_ = false;
  bool silent_ = false;
  bool lost_ = false;
  std::uint64_t silences_ = 0;
  std::uint64_t trips_ = 0;
};

// Up to kMaxNodes monitored producers, addressed by a small slot index chosen by the caller.
class HeartbeatMonitor {
 public:
  static constexpr std::size_t kMaxNodes = 8;
  struct Event {
    bool lost = false;     // transition alive -> lost
    bool regained = false; // transition lost -> alive
  };

  explicit HeartbeatMonitor(std::int64_t timeout_ns) { timeout_ns_.fill(timeout_ns); }
  // CiA 301 consumer heartbeat time of one slot (OD 0x1016); 0 = not monitored.
  void setTimeout(std::size_t slot, std::int64_t timeout_ns) {
    if (slot < kMaxNodes) timeout_ns_[slot] = timeout_ns;
  }
  std::int64_t timeout_ns(std::size_t slot) const { return slot < kMaxNodes ? timeout_ns_[slot] : 0; }
  // Start monitoring slot at time now (a node that never speaks is lost after one timeout).
  void arm(std::size_t slot, std::int64_t now_ns) {
    if (slot >= kMaxNodes) return;
    nodes_[slot] = Node{true, now_ns, false, nodes_[slot].losses};
  }
  Event onHeartbeat(std::size_t slot, std::int64_t now_ns) {
    Event e;
    if (slot >= kMaxNodes) return e;
    Node& n = nodes_[slot];
    if (n.lost) e.regained = true;
    n.armed = true;
    n.last_ns = now_ns;
    n.lost = false;
    return e;
  }
  Event check(std::size_t slot, std::int64_t now_ns) {
    Event e;
    if (slot >= kMaxNodes) return e;
    Node& n = nodes_[slot];
    if (n.armed && !n.lost && timeout_ns_[slot] > 0 && now_ns - n.last_ns > timeout_ns_[slot]) {
      n.lost = true;
      ++n.losses;
      e.lost = true;
    }
    return e;
  }
  // A slot that is not monitored (timeout 0) counts as alive once armed: its data are used.
  bool alive(std::size_t slot) const { return slot < kMaxNodes && nodes_[slot].armed && !nodes_[slot].lost; }
  std::uint64_t losses(std::size_t slot) const { return slot < kMaxNodes ? nodes_[slot].losses : 0; }

 private:
  struct Node {
    bool armed = false;
    std::int64_t last_ns = 0;
    bool lost = false;
    std::uint64_t losses = 0;
  };
  std::array<std::int64_t, kMaxNodes> timeout_ns_{};
  std::array<Node, kMaxNodes> nodes_{};
};

}  // namespace adcs::fsw
