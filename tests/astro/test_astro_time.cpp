// Time scales: calendar <-> Julian date (published examples), leap seconds (IERS Bulletin C),
// mission time in integer nanoseconds, GMST (Vallado Example 3-5).
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/astro/constants.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/time.hpp"

namespace {

using namespace adcs::astro;

TEST(Time, JulianDatePublishedExamples) {
  auto j2000 = julianDateFromCalendar({2000, 1, 1, 12, 0, 0.0});
  ASSERT_TRUE(j2000);
  EXPECT_EQ(j2000->day, 2451544.5);
  EXPECT_EQ(j2000->fraction, 0.5);
  // Meeus, Astronomical Algorithms, Example 7.a: 1957 Oct 4.81 = JD 2436116.31
  auto sputnik = julianDateFromCalendar({1957, 10, 4, 19, 26, 24.0});
  ASSERT_TRUE(sputnik);
  EXPECT_NEAR(sputnik->total(), 2436116.31, 1e-9);
  // Vallado, Fundamentals of Astrodynamics, Example 3-4: 1996 Oct 26 14:20 UT = JD 2450383.09722222
  auto v = julianDateFromCalendar({1996, 10, 26, 14, 20, 0.0});
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->total(), 2450383.09722222, 1e-8);
  // Leap day and century rules
  auto leap = julianDateFromCalendar({2024, 2, 29, 0, 0, 0.0});
  ASSERT_TRUE(leap);
  EXPECT_EQ(leap->day, 2460369.5);
  EXPECT_FALSE(julianDateFromCalendar({2100, 2, 29, 0, 0, 0.0}));
}

TEST(Time, CalendarRoundTripToTheNanosecond) {
  for (int y : {1900, 1972, 1999, 2026, 2099}) {
    for (int mo : {1, 2, 7, 12}) {
      const CalendarTime t{y, mo, 28, 23, 59, 59.123456789};
      auto jd = julianDateFromCalendar(t);
      ASSERT_TRUE(jd);
      auto back = calendarFromJulianDate(*jd);
      ASSERT_TRUE(back);
      EXPECT_EQ(back->year, y);
      EXPECT_EQ(back->month, mo);
      EXPECT_EQ(back->dayOfMonth, 28);
      EXPECT_EQ(back->hour, 23);
      EXPECT_EQ(back->minute, 59);
      EXPECT_NEAR(back->second, 59.123456789, 2e-6);  // fraction of a day holds ~10 us at worst
    }
  }
}

TEST(Time, BadCalendarFieldsAreNamed) {
  EXPECT_EQ(julianDateFromCalendar({1899, 12, 31, 0, 0, 0.0}).error().field, "year");
  EXPECT_EQ(julianDateFromCalendar({2101, 1, 1, 0, 0, 0.0}).error().field, "year");
  EXPECT_EQ(julianDateFromCalendar({2026, 13, 1, 0, 0, 0.0}).error().field, "month");
  EXPECT_EQ(julianDateFromCalendar({2026, 4, 31, 0, 0, 0.0}).error().field, "dayOfMonth");
  EXPECT_EQ(julianDateFromCalendar({2026, 4, 1, 24, 0, 0.0}).error().field, "hour");
  EXPECT_EQ(julianDateFromCalendar({2026, 4, 1, 0, 60, 0.0}).error().field, "minute");
  EXPECT_EQ(julianDateFromCalendar({2026, 4, 1, 0, 0, 61.0}).error().field, "second");
  EXPECT_EQ(julianDateFromCalendar({2026, 4, 1, 0, 0, std::nan("")}).error().code, ErrorCode::NotFinite);
  EXPECT_EQ(calendarFromJulianDate({std::nan(""), 0.0}).error().code, ErrorCode::NotFinite);
}

TEST(Time, Iso8601) {
  auto t = parseIso8601Utc("2026-12-13T12:00:00Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->year, 2026);
  EXPECT_EQ(t->dayOfMonth, 13);
  EXPECT_EQ(t->hour, 12);
  auto frac = parseIso8601Utc("2026-12-13T12:00:01.250Z");
  ASSERT_TRUE(frac);
  EXPECT_DOUBLE_EQ(frac->second, 1.25);
  EXPECT_EQ(formatIso8601Utc(*frac), "2026-12-13T12:00:01.250Z");
  EXPECT_EQ(parseIso8601Utc("2026-12-13 12:00:00").error().code, ErrorCode::ParseError);
  EXPECT_EQ(parseIso8601Utc("2026-12-13T12:00:00").error().code, ErrorCode::ParseError);
  EXPECT_EQ(parseIso8601Utc("2026-02-30T12:00:00Z").error().field, "dayOfMonth");
  EXPECT_EQ(parseIso8601Utc("2026-1x-13T12:00:00Z").error().field, "month");
  EXPECT_EQ(parseIso8601Utc("1800-01-01T00:00:00Z").error().field, "year");
}

TEST(Time, LeapSecondsAndTt) {
  auto at = [](int y, int m, int d, int h, int mi, double s) { return *julianDateFromCalendar({y, m, d, h, mi, s}); };
  EXPECT_EQ(*taiMinusUtc(at(1972, 1, 1, 0, 0, 0.0)), 10.0);
  EXPECT_EQ(*taiMinusUtc(at(1999, 1, 1, 0, 0, 0.0)), 32.0);
  EXPECT_EQ(*taiMinusUtc(at(2016, 12, 31, 23, 59, 59.0)), 36.0);
  EXPECT_EQ(*taiMinusUtc(at(2017, 1, 1, 0, 0, 0.0)), 37.0);
  EXPECT_EQ(*taiMinusUtc(at(2026, 12, 13, 12, 0, 0.0)), 37.0);
  EXPECT_DOUBLE_EQ(*ttMinusUtc(at(2026, 12, 13, 12, 0, 0.0)), 69.184);
  auto before = taiMinusUtc(at(1971, 12, 31, 0, 0, 0.0));
  ASSERT_FALSE(before);
  EXPECT_EQ(before.error().field, "jdUtc");
  auto tt = ttFromUtc(at(2026, 12, 13, 12, 0, 0.0));
  ASSERT_TRUE(tt);
  EXPECT_NEAR(secondsBetween(*tt, at(2026, 12, 13, 12, 0, 0.0)), 69.184, 1e-6);
}

TEST(Time, MissionTimeIsExactIntegerNanoseconds) {
  const MissionEpoch epoch{*julianDateFromCalendar({2026, 12, 13, 12, 0, 0.0})};
  const std::int64_t t_ns = 3LL * 86400LL * 1000000000LL + 3600LL * 1000000000LL + 1;  // 3 d 1 h 1 ns
  const JulianDate jd = julianDateAt(epoch, t_ns);
  auto cal = calendarFromJulianDate(jd);
  ASSERT_TRUE(cal);
  EXPECT_EQ(cal->dayOfMonth, 16);
  EXPECT_EQ(cal->hour, 13);
  EXPECT_EQ(cal->minute, 0);
  auto back = missionTimeAt(epoch, jd);
  ASSERT_TRUE(back);
  EXPECT_NEAR(static_cast<double>(*back - t_ns), 0.0, 20.0);  // fraction-of-day resolution ~10 ns
  EXPECT_EQ(*missionTimeAt(epoch, epoch.jdUtc), 0);
  const JulianDate neg = julianDateAt(epoch, -1000000000LL);
  EXPECT_NEAR(secondsBetween(neg, epoch.jdUtc), -1.0, 1e-9);
  EXPECT_GE(neg.fraction, 0.0);
  EXPECT_LT(neg.fraction, 1.0);
}

TEST(Time, DecimalYear) {
  EXPECT_NEAR(*decimalYear(*julianDateFromCalendar({2026, 7, 2, 12, 0, 0.0})), 2026.5, 1e-12);
  EXPECT_NEAR(*decimalYear(*julianDateFromCalendar({2024, 1, 1, 0, 0, 0.0})), 2024.0, 1e-12);
}

TEST(Gmst, ValladoExample3_5) {
  // Vallado, Fundamentals of Astrodynamics, Example 3-5: 1992 Aug 20 12:14 UT1 -> 152.578787810 deg
  auto jd = julianDateFromCalendar({1992, 8, 20, 12, 14, 0.0});
  ASSERT_TRUE(jd);
  auto g = gmst(*jd);
  ASSERT_TRUE(g);
  EXPECT_NEAR(*g * kRadToDeg, 152.578787810, 1e-6);
  EXPECT_NEAR(gmstRad(jd->total()), *g, 1e-9);
  // At J2000.0 GMST = 280.46061837 deg (IAU-82 at T = 0: 67310.54841 s)
  EXPECT_NEAR(gmstRad(kJulianDateJ2000) * kRadToDeg, 67310.54841 / 240.0, 1e-9);
  EXPECT_EQ(gmst({std::nan(""), 0.0}).error().code, ErrorCode::NotFinite);
}

}  // namespace
