// Pipeline stage "time" (cycle_time.hpp): dt from successive mission times, jumps (OBC clock set, a
// step backwards, a gap beyond time.maxGapPeriods periods + time.maxGapMargin), the split Julian date.
#include <gtest/gtest.h>

#include "adcs/flight/cycle_time.hpp"
#include "adcs/flight/ephemeris.hpp"

using namespace adcs::flight;

namespace {
MissionTime at(double t_s) {
  MissionTime m;
  m.sinceEpoch_ns = static_cast<std::int64_t>(t_s * 1e9 + 0.5);
  m.epochJdUtcDay = 2460127.5;
  m.epochJdUtcFraction = 0.25;
  return m;
}
}  // namespace

TEST(FlightCycleTime, FirstCycleUsesThePeriodThenTheDifference) {
  CycleClock clock;
  const TimeParameters p;
  const CycleTime c0 = clock.advance(at(10.0), false, 0.1, p);
  EXPECT_DOUBLE_EQ(c0.dt_s, 0.1);
  EXPECT_FALSE(c0.jumped) << "the first cycle is no jump";
  const CycleTime c1 = clock.advance(at(10.13), false, 0.1, p);
  EXPECT_NEAR(c1.dt_s, 0.13, 1e-6);  // the timeline (s since J2000) resolves ~1e-7 s
  EXPECT_FALSE(c1.jumped);
  // Timeline seconds of the epoch plus the time since it; the fraction advances by t / 86400.
  EXPECT_NEAR(c1.t_s, timelineSeconds(2460127.5, 0.25) + 10.13, 1e-6);
  EXPECT_DOUBLE_EQ(c1.jdUtcDay, 2460127.5);
  EXPECT_NEAR(c1.jdUtcFraction, 0.25 + 10.13 / 86400.0, 1e-15);
}

TEST(FlightCycleTime, JumpsFallBackToThePeriod) {
  const TimeParameters p;  // 5 periods + 1 s = 1.5 s at 10 Hz
  struct Case {
    const char* what;
    double next_s;
    bool timeSet;
    bool jump;
  };
  const Case cases[] = {
      {"a gap within the limit is bridged", 11.49, false, false},
      {"a gap beyond 5 periods + 1 s", 11.51, false, true},
      {"the same instant again", 10.0, false, true},
      {"backwards", 9.0, false, true},
      {"the OBC set the clock", 10.1, true, true},
  };
  for (const Case& c : cases) {
    CycleClock clock;
    clock.advance(at(10.0), false, 0.1, p);
    const CycleTime t = clock.advance(at(c.next_s), c.timeSet, 0.1, p);
    EXPECT_EQ(t.jumped, c.jump) << c.what;
    if (c.jump) {
      EXPECT_DOUBLE_EQ(t.dt_s, 0.1) << c.what;
    } else {
      EXPECT_NEAR(t.dt_s, c.next_s - 10.0, 1e-6) << c.what;
    }
  }
}

TEST(FlightCycleTime, TheGapLimitIsAParameterAndResetForgetsTheLastTime) {
  TimeParameters p;
  p.maxGapPeriods = 20.0;  // 2 s + 1 s
  CycleClock clock;
  clock.advance(at(10.0), false, 0.1, p);
  EXPECT_FALSE(clock.advance(at(12.9), false, 0.1, p).jumped);
  EXPECT_TRUE(clock.advance(at(16.0), false, 0.1, p).jumped);
  clock.reset();
  const CycleTime first = clock.advance(at(0.5), false, 0.1, p);
  EXPECT_FALSE(first.jumped) << "after reset the next cycle is a first cycle, not a backwards jump";
  EXPECT_DOUBLE_EQ(first.dt_s, 0.1);
}
