#pragma once
// Wall-clock pacing for `--clock realtime` and `--clock scaled:K` (ARCHITECTURE.md "Time"): cycle k starts
// at the absolute CLOCK_MONOTONIC deadline start + k * period / K, reached with
// clock_nanosleep(TIMER_ABSTIME) -- never a relative sleep, so lateness never accumulates into drift.
// The last spin_ns before each deadline are busy-waited (not slept), so the wake-up latency of the
// kernel/hypervisor is paid before the deadline instead of after it. Every cycle's lateness (time the
// pacer returns minus deadline) is measured; a cycle whose lateness exceeds the
// miss threshold is a deadline miss. A late cycle is not skipped: the schedule stays absolute and the
// next cycles run back to back until the plant has caught up with wall time (the sim time must stay
// tied to wall time in a HIL run), and every one of them is counted.
#include <cstdint>

namespace adcs::daemon {

struct LatenessStats {
  std::uint64_t cycles = 0;
  std::uint64_t misses = 0;         // lateness > miss threshold
  std::int64_t maxLateness_ns = 0;
  double sumLateness_ns = 0.0;      // for the mean
  double meanLateness_ns() const { return cycles ? sumLateness_ns / static_cast<double>(cycles) : 0.0; }
};

std::int64_t monotonicNow_ns();

class DeadlinePacer {
 public:
  // wallPeriod_ns: the sim period divided by the scale factor. missThreshold_ns: lateness that counts as
  // a miss (default choice: 10 % of the wall period, docs/running.md). spin_ns: the pacer sleeps until
  // spin_ns before the deadline and busy-waits the rest, so it is already on the CPU at the deadline and
  // pays no wake-up latency there (0 = off; the two-argument form uses defaultSpin_ns()).
  DeadlinePacer(std::int64_t wallPeriod_ns, std::int64_t missThreshold_ns);
  DeadlinePacer(std::int64_t wallPeriod_ns, std::int64_t missThreshold_ns, std::int64_t spin_ns);
  // 0 (off): a 1 ms spin was measured and gave no improvement on the development VM, docs/performance.md
  // "Timing".
  static std::int64_t defaultSpin_ns(std::int64_t wallPeriod_ns);

  // Sets cycle 0's deadline to now (call right before the first cycle).
  void start();
  // Sleeps until the deadline of the next cycle and returns its lateness in ns (>= 0).
  std::int64_t waitNext();
  // Deadline of the cycle that waitNext() will wait for (absolute CLOCK_MONOTONIC ns).
  std::int64_t nextDeadline_ns() const { return start_ns_ + static_cast<std::int64_t>(next_) * wallPeriod_ns_; }
  const LatenessStats& stats() const { return stats_; }
  std::int64_t wallPeriod_ns() const { return wallPeriod_ns_; }

 private:
  std::int64_t wallPeriod_ns_;
  std::int64_t missThreshold_ns_;
  std::int64_t spin_ns_;
  std::int64_t start_ns_ = 0;
  std::uint64_t next_ = 0;
  LatenessStats stats_{};
};

// Best-effort real-time setup for `--clock realtime`: SCHED_FIFO at `priority` and mlockall. Each step
// is tried only when asked and reports whether the kernel permitted it (an unprivileged user usually
// gets EPERM: the run goes on with the normal scheduler and says so).
struct RealtimeSetupResult {
  bool fifo = false;
  bool locked = false;
  int fifoErrno = 0;
  int lockErrno = 0;
};
RealtimeSetupResult trySetupRealtime(bool wantFifo, int priority, bool wantLock);

}  // namespace adcs::daemon
