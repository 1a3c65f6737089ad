// Calendar <-> Julian date, leap seconds, mission time (see time.hpp for the documented choices).
#include "adcs/astro/time.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "adcs/astro/constants.hpp"

namespace adcs::astro {
namespace {

constexpr double kJdUnixEpoch = 2440587.5;  // 1970-01-01 00:00

// Days since 1970-01-01 of a proleptic Gregorian date (exact integer algorithm, H. Hinnant's
// days_from_civil), valid for every date in range.
long daysFromCivil(long y, long m, long d) noexcept {
  y -= (m <= 2) ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void civilFromDays(long z, int& y, int& m, int& d) noexcept {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long yy = yoe + era * 400;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  yy += (m <= 2) ? 1 : 0;
  y = static_cast<int>(yy);
}

bool isLeapYear(int y) noexcept { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int daysInMonth(int y, int m) noexcept {
  static constexpr std::array<int, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (m == 2 && isLeapYear(y)) return 29;
  return kDays[static_cast<std::size_t>(m - 1)];
}

double jdMidnight(int y, int m, int d) noexcept {
  return kJdUnixEpoch + static_cast<double>(daysFromCivil(y, m, d));
}

// IERS leap-second table: TAI - UTC from the given UTC date (Bulletin C 1972..2017).
struct LeapSecond {
  int year;
  int month;
  double taiMinusUtc;
};
constexpr std::array<LeapSecond, 28> kLeapSeconds{{
    {1972, 1, 10}, {1972, 7, 11}, {1973, 1, 12}, {1974, 1, 13}, {1975, 1, 14}, {1976, 1, 15},
    {1977, 1, 16}, {1978, 1, 17}, {1979, 1, 18}, {1980, 1, 19}, {1981, 7, 20}, {1982, 7, 21},
    {1983, 7, 22}, {1985, 7, 23}, {1988, 1, 24}, {1990, 1, 25}, {1991, 1, 26}, {1992, 7, 27},
    {1993, 7, 28}, {1994, 7, 29}, {1996, 1, 30}, {1997, 7, 31}, {1999, 1, 32}, {2006, 1, 33},
    {2009, 1, 34}, {2012, 7, 35}, {2015, 7, 36}, {2017, 1, 37},
}};

bool finite(const JulianDate& jd) noexcept { return std::isfinite(jd.day) && std::isfinite(jd.fraction); }

bool parseInt(std::string_view s, int& out) {
  if (s.empty()) return false;
  const auto* first = s.data();
  const auto* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

}  // namespace

JulianDate normalised(const JulianDate& jd) noexcept {
  // Put the whole-day part in `day` (ending in .5) and keep the fraction in [0,1).
  double day = jd.day;
  double frac = jd.fraction;
  const double dayShift = day - 0.5 - std::floor(day - 0.5);  // part of `day` beyond the .5 grid
  day -= dayShift;
  frac += dayShift;
  const double whole = std::floor(frac);
  day += whole;
  frac -= whole;
  if (frac >= 1.0) {  // rounding guard
    day += 1.0;
    frac -= 1.0;
  }
  return JulianDate{day, frac};
}

JulianDate addSeconds(const JulianDate& jd, double seconds) noexcept {
  return normalised(JulianDate{jd.day, jd.fraction + seconds / kSecondsPerDay});
}

double secondsBetween(const JulianDate& a, const JulianDate& b) noexcept {
  return ((a.day - b.day) + (a.fraction - b.fraction)) * kSecondsPerDay;
}

double julianCenturiesSinceJ2000(const JulianDate& jd) noexcept {
  return ((jd.day - kJulianDateJ2000) + jd.fraction) / kDaysPerJulianCentury;
}

Result<JulianDate> julianDateFromCalendar(const CalendarTime& t) {
  if (t.year < kMinYear || t.year > kMaxYear) return makeError(ErrorCode::OutOfRange, "year", "year outside 1900..2100");
  if (t.month < 1 || t.month > 12) return makeError(ErrorCode::OutOfRange, "month", "month outside 1..12");
  if (t.dayOfMonth < 1 || t.dayOfMonth > daysInMonth(t.year, t.month)) {
    return makeError(ErrorCode::OutOfRange, "dayOfMonth", "day outside the month");
  }
  if (t.hour < 0 || t.hour > 23) return makeError(ErrorCode::OutOfRange, "hour", "hour outside 0..23");
  if (t.minute < 0 || t.minute > 59) return makeError(ErrorCode::OutOfRange, "minute", "minute outside 0..59");
  if (!std::isfinite(t.second)) return makeError(ErrorCode::NotFinite, "second", "second is NaN or infinite");
  if (t.second < 0.0 || t.second >= 61.0) return makeError(ErrorCode::OutOfRange, "second", "second outside [0, 61)");
  const double frac = (t.second + 60.0 * t.minute + 3600.0 * t.hour) / kSecondsPerDay;
  return normalised(JulianDate{jdMidnight(t.year, t.month, t.dayOfMonth), frac});
}

Result<CalendarTime> calendarFromJulianDate(const JulianDate& jdIn) {
  if (!finite(jdIn)) return makeError(ErrorCode::NotFinite, "jd", "Julian date is NaN or infinite");
  const JulianDate jd = normalised(jdIn);
  const double daysSinceUnix = jd.day - kJdUnixEpoch;
  if (daysSinceUnix < -30000.0 || daysSinceUnix > 50000.0) {
    return makeError(ErrorCode::OutOfRange, "jd", "Julian date outside years 1900..2100");
  }
  long days = std::lround(daysSinceUnix);
  // time of day rounded to the nanosecond
  auto ns = static_cast<long long>(std::llround(jd.fraction * 86400.0e9));
  if (ns >= 86400LL * 1000000000LL) {
    ns -= 86400LL * 1000000000LL;
    ++days;
  }
  CalendarTime t;
  civilFromDays(days, t.year, t.month, t.dayOfMonth);
  if (t.year < kMinYear || t.year > kMaxYear) return makeError(ErrorCode::OutOfRange, "jd", "year outside 1900..2100");
  const long long secOfDay = ns / 1000000000LL;
  t.hour = static_cast<int>(secOfDay / 3600);
  t.minute = static_cast<int>((secOfDay % 3600) / 60);
  t.second = static_cast<double>(secOfDay % 60) + static_cast<double>(ns % 1000000000LL) * 1e-9;
  return t;
}

Result<CalendarTime> parseIso8601Utc(std::string_view s) {
  // YYYY-MM-DDTHH:MM:SS[.fff...]Z
  if (s.size() < 20 || s[4] != '-' || s[7] != '-' || (s[10] != 'T' && s[10] != 't') || s[13] != ':' ||
      s[16] != ':' || (s.back() != 'Z' && s.back() != 'z')) {
    return makeError(ErrorCode::ParseError, "utc", "expected YYYY-MM-DDTHH:MM:SS[.fff]Z");
  }
  CalendarTime t;
  if (!parseInt(s.substr(0, 4), t.year)) return makeError(ErrorCode::ParseError, "year", "bad year digits");
  if (!parseInt(s.substr(5, 2), t.month)) return makeError(ErrorCode::ParseError, "month", "bad month digits");
  if (!parseInt(s.substr(8, 2), t.dayOfMonth)) return makeError(ErrorCode::ParseError, "dayOfMonth", "bad day digits");
  if (!parseInt(s.substr(11, 2), t.hour)) return makeError(ErrorCode::ParseError, "hour", "bad hour digits");
  if (!parseInt(s.substr(14, 2), t.minute)) return makeError(ErrorCode::ParseError, "minute", "bad minute digits");
  const std::string_view sec = s.substr(17, s.size() - 18);
  if (sec.size() < 2 || sec[0] < '0' || sec[0] > '9' || sec[1] < '0' || sec[1] > '9' ||
      (sec.size() > 2 && sec[2] != '.')) {
    return makeError(ErrorCode::ParseError, "second", "bad second digits");
  }
  auto [ptr, ec] = std::from_chars(sec.data(), sec.data() + sec.size(), t.second);
  if (ec != std::errc() || ptr != sec.data() + sec.size()) {
    return makeError(ErrorCode::ParseError, "second", "bad second digits");
  }
  // Validate ranges through the conversion.
  auto jd = julianDateFromCalendar(t);
  if (!jd) return tl::unexpected(jd.error());
  return t;
}

std::string formatIso8601Utc(const CalendarTime& t) {
  char buf[40];
  const double sec = std::floor(t.second * 1000.0 + 0.5) / 1000.0;
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%06.3fZ", t.year, t.month, t.dayOfMonth, t.hour,
                t.minute, sec);
  return std::string(buf);
}

Result<double> taiMinusUtc(const JulianDate& jdUtc) {
  if (!finite(jdUtc)) return makeError(ErrorCode::NotFinite, "jdUtc", "date is NaN or infinite");
  const double jd = jdUtc.total();
  if (jd < jdMidnight(1972, 1, 1)) {
    return makeError(ErrorCode::OutOfRange, "jdUtc", "no leap-second table before 1972-01-01 (UTC was rubber)");
  }
  double value = kLeapSeconds[0].taiMinusUtc;
  for (const auto& ls : kLeapSeconds) {
    if (jd >= jdMidnight(ls.year, ls.month, 1)) value = ls.taiMinusUtc;
  }
  return value;
}

Result<double> ttMinusUtc(const JulianDate& jdUtc) {
  auto tai = taiMinusUtc(jdUtc);
  if (!tai) return tai;
  return *tai + 32.184;
}

Result<JulianDate> ttFromUtc(const JulianDate& jdUtc) {
  auto dt = ttMinusUtc(jdUtc);
  if (!dt) return tl::unexpected(dt.error());
  return addSeconds(jdUtc, *dt);
}

JulianDate julianDateAt(const MissionEpoch& epoch, std::int64_t missionTime_ns) noexcept {
  constexpr std::int64_t kNsPerDay = 86400LL * 1000000000LL;
  const std::int64_t wholeDays = missionTime_ns / kNsPerDay;
  const std::int64_t remNs = missionTime_ns % kNsPerDay;
  return normalised(JulianDate{epoch.jdUtc.day + static_cast<double>(wholeDays),
                               epoch.jdUtc.fraction + static_cast<double>(remNs) / static_cast<double>(kNsPerDay)});
}

Result<std::int64_t> missionTimeAt(const MissionEpoch& epoch, const JulianDate& jdUtc) {
  if (!finite(jdUtc) || !finite(epoch.jdUtc)) return makeError(ErrorCode::NotFinite, "jdUtc", "date is NaN or infinite");
  const double dayDiff = jdUtc.day - epoch.jdUtc.day;
  const double fracDiff = jdUtc.fraction - epoch.jdUtc.fraction;
  if (std::fabs(dayDiff) > 106000.0) return makeError(ErrorCode::OutOfRange, "jdUtc", "more than 290 years from the epoch");
  const auto dayNs = static_cast<std::int64_t>(std::llround(dayDiff)) * 86400LL * 1000000000LL;
  const auto fracNs = static_cast<std::int64_t>(std::llround(fracDiff * 86400.0e9));
  return dayNs + fracNs;
}

Result<double> decimalYear(const JulianDate& jdUtc) {
  auto cal = calendarFromJulianDate(jdUtc);
  if (!cal) return tl::unexpected(cal.error());
  const double jan1 = jdMidnight(cal->year, 1, 1);
  const double daysInYear = isLeapYear(cal->year) ? 366.0 : 365.0;
  const JulianDate n = normalised(jdUtc);
  return static_cast<double>(cal->year) + ((n.day - jan1) + n.fraction) / daysInYear;
}

}  // namespace adcs::astro
