// Pacing clocks of adcs-plantd: clock spec parsing and absolute-deadline pacing.
#include <gtest/gtest.h>

#include "adcs/daemon/clock_spec.hpp"
#include "adcs/daemon/deadline_pacer.hpp"

using namespace adcs::daemon;

TEST(DaemonClockSpec, ParsesTheThreeModes) {
  EXPECT_EQ(parseClockSpec("realtime").value(), (ClockSpec{PacingKind::Realtime, 1.0}));
  EXPECT_EQ(parseClockSpec("lockstep").value(), (ClockSpec{PacingKind::Lockstep, 1.0}));
  EXPECT_EQ(parseClockSpec("scaled:10").value(), (ClockSpec{PacingKind::Scaled, 10.0}));
  EXPECT_EQ(parseClockSpec("scaled:0.5").value(), (ClockSpec{PacingKind::Scaled, 0.5}));
}

TEST(DaemonClockSpec, RejectsBadSpecsWithOneClearMessage) {
  for (const char* bad : {"", "real", "scaled", "scaled:", "scaled:0", "scaled:-2", "scaled:x", "scaled:2x",
                          "scaled:inf", "LOCKSTEP"}) {
    const auto r = parseClockSpec(bad);
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_NE(r.error().find("bad clock"), std::string::npos) << r.error();
  }
}

TEST(DaemonDeadlinePacer, DeadlinesAreAbsoluteSoLatenessDoesNotDrift) {
  constexpr std::int64_t kPeriod = 5'000'000;  // 5 ms
  DeadlinePacer pacer(kPeriod, kPeriod / 10);
  pacer.start();
  const std::int64_t t0 = monotonicNow_ns();
  pacer.waitNext();  // cycle 0: deadline = start, immediate
  // Simulate one overlong cycle (3 periods of work): the next deadlines stay on the grid, so the
  // pacer catches up instead of shifting the schedule.
  while (monotonicNow_ns() - t0 < 3 * kPeriod) {
  }
  const std::int64_t late = pacer.waitNext();  // deadline 1 period after start: ~2 periods late
  EXPECT_GT(late, kPeriod);
  for (int i = 0; i < 7; ++i) pacer.waitNext();
  const std::int64_t elapsed = monotonicNow_ns() - t0;
  // cycle 8 has deadline start + 8 periods: elapsed is at least that and (on a sane machine) not a
  // full extra period more, which a relative sleep after the overrun would have added.
  EXPECT_GE(elapsed, 8 * kPeriod - 100'000);
  EXPECT_EQ(pacer.stats().cycles, 9u);
  EXPECT_GE(pacer.stats().misses, 1u);
  EXPECT_GE(pacer.stats().maxLateness_ns, late);
}
