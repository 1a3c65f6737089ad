#include "adcs/daemon/deadline_pacer.hpp"

#include <cerrno>
#include <ctime>
#include <sched.h>
#include <sys/mman.h>

namespace adcs::daemon {
namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;

timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}
}  // namespace

std::int64_t monotonicNow_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + static_cast<std::int64_t>(ts.tv_nsec);
}

std::int64_t DeadlinePacer::defaultSpin_ns(std::int64_t wallPeriod_ns) {
  // Off: a 1 ms spin (period/100) was measured over 10^4 real-time cycles on the development VM and did
  // not change the lateness distribution (docs/performance.md "Timing"); the late wake-ups there are
  // 10-150 ms stalls of the whole vCPU, which a spin before the deadline cannot absorb. The spin stays
  // available through the three-argument constructor for a machine whose wake-up latency is the limit.
  (void)wallPeriod_ns;
  return 0;
}

DeadlinePacer::DeadlinePacer(std::int64_t wallPeriod_ns, std::int64_t missThreshold_ns)
    : DeadlinePacer(wallPeriod_ns, missThreshold_ns, defaultSpin_ns(wallPeriod_ns)) {}

DeadlinePacer::DeadlinePacer(std::int64_t wallPeriod_ns, std::int64_t missThreshold_ns, std::int64_t spin_ns)
    : wallPeriod_ns_(wallPeriod_ns > 0 ? wallPeriod_ns : 1),
      missThreshold_ns_(missThreshold_ns),
      spin_ns_(spin_ns > 0 ? spin_ns : 0) {}

void DeadlinePacer::start() {
  start_ns_ = monotonicNow_ns();
  next_ = 0;
  stats_ = {};
}

std::int64_t DeadlinePacer::waitNext() {
  const std::int64_t deadline = nextDeadline_ns();
  const std::int64_t wake = deadline - spin_ns_;
  const timespec ts = toTimespec(wake);
  // Absolute sleep to the wake-up point; EINTR (a signal such as SIGINT) returns early: loop until the
  // wake-up point or let the caller notice its stop flag after the cycle.
  if (monotonicNow_ns() < wake) {
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (monotonicNow_ns() >= wake) break;
    }
  }
  // The last spin_ns: busy-wait on the clock (vDSO, no system call), already running at the deadline.
  std::int64_t now = monotonicNow_ns();
  while (now < deadline) now = monotonicNow_ns();
  const std::int64_t lateness = now - deadline;
  const std::int64_t clamped = lateness > 0 ? lateness : 0;
  ++stats_.cycles;
  stats_.sumLateness_ns += static_cast<double>(clamped);
  if (clamped > stats_.maxLateness_ns) stats_.maxLateness_ns = clamped;
  if (clamped > missThreshold_ns_) ++stats_.misses;
  ++next_;
  return clamped;
}

RealtimeSetupResult trySetupRealtime(bool wantFifo, int priority, bool wantLock) {
  RealtimeSetupResult r;
  if (wantFifo) {
    sched_param sp{};
    sp.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      r.fifo = true;
    } else {
      r.fifoErrno = errno;
    }
  }
  if (wantLock) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.locked = true;
    } else {
      r.lockErrno = errno;
    }
  }
  return r;
}

}  // namespace adcs::daemon
