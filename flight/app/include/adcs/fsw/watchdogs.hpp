#pragma once
// Wall-time and bus-time watchdogs of adcs-fsw (issue 6). They live only in the process, never in
// flight/core (ARCHITECTURE.md "Time"). The caller passes times in.
//  - SyncWatchdog: SYNC not seen for N expected periods (wall time) -> trips once; the executive then
//    turns the magnetorquers off, sends EMCY and requests Stand-by. Re-arms on the next SYNC.
//    In lock-step the plant may be paused, so the timeout is relaxed to a fixed wall time and says so.
//  - HeartbeatMonitor: a sensor node's heartbeat (1 Hz) not seen for `timeout` of bus time -> that
//    node's sensors are invalid until its heartbeat returns. Bus time is the SYNC-derived time
//    (cycles x period), so lock-step runs are deterministic; in real time it tracks wall time.
#include <array>
#include <cstdint>

namespace adcs::fsw {

class SyncWatchdog {
 public:
  explicit SyncWatchdog(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}
  void onSync(std::int64_t now_ns) {
    last_ns_ = now_ns;
    seen_ = true;
    tripped_ = false;
  }
  // Returns true exactly once per loss (the transition into "lost").
  bool check(std::int64_t now_ns) {
    if (!seen_ || tripped_) return false;
    if (now_ns - last_ns_ > timeout_ns_) {
      tripped_ = true;
      ++trips_;
      return true;
    }
    return false;
  }
  bool lost() const { return tripped_; }
  std::uint64_t trips() const { return trips_; }
  std::int64_t timeout_ns() const { return timeout_ns_; }
  std::int64_t lastSync_ns() const { return last_ns_; }

 private:
  std::int64_t timeout_ns_;
  std::int64_t last_ns_ = 0;
  bool seen_ = false;
  bool tripped_ = false;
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

  explicit HeartbeatMonitor(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}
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
    if (n.armed && !n.lost && now_ns - n.last_ns > timeout_ns_) {
      n.lost = true;
      ++n.losses;
      e.lost = true;
    }
    return e;
  }
  bool alive(std::size_t slot) const { return slot < kMaxNodes && nodes_[slot].armed && !nodes_[slot].lost; }
  std::uint64_t losses(std::size_t slot) const { return slot < kMaxNodes ? nodes_[slot].losses : 0; }

 private:
  struct Node {
    bool armed = false;
    std::int64_t last_ns = 0;
    bool lost = false;
    std::uint64_t losses = 0;
  };
  std::int64_t timeout_ns_;
  std::array<Node, kMaxNodes> nodes_{};
};

}  // namespace adcs::fsw
