#pragma once
// Time scales, calendar <-> Julian date and mission time (ARCHITECTURE.md "Time": time is a value,
// 64-bit integer nanoseconds since the scenario epoch; nothing here reads a clock).
//
// Choices (docs/astro.md): UT1 = UTC (|UT1-UTC| < 0.9 s, i.e. < 0.004 deg of Earth rotation);
// TAI-UTC from the IERS leap-second table 1972-01-01 .. 2017-01-01 (37 s), held constant after the
// last entry (IERS Bulletin C: no leap second announced through the mission dates); TT = TAI + 32.184 s.
#include <cstdint>
#include <string>
#include <string_view>

#include "adcs/astro/error.hpp"

namespace adcs::astro {

/// A Julian date split for precision, as Vallado's jday(): `day` holds the part ending in .5
/// (midnight of the civil day), `fraction` the time of day in days, in [0, 1).
/// The time scale is the caller's (named in variables: jdUtc, jdTt, ...).
struct JulianDate {
  double day{0.0};
  double fraction{0.0};
  [[nodiscard]] double total() const noexcept { return day + fraction; }
};

/// Gregorian calendar date and time of day (UTC unless stated).
struct CalendarTime {
  int year{2000};
  int month{1};    // 1..12
  int dayOfMonth{1};  // 1..31
  int hour{0};     // 0..23
  int minute{0};   // 0..59
  double second{0.0};  // [0, 61) (60.x only inside a leap second)
};

/// Valid calendar range of the conversions: years 1900..2100 (Vallado jday algorithm validity).
inline constexpr int kMinYear = 1900;
inline constexpr int kMaxYear = 2100;

/// Calendar -> split Julian date. Errors: OutOfRange naming "year", "month", "dayOfMonth", "hour",
/// "minute" or "second"; NotFinite for a NaN second.
Result<JulianDate> julianDateFromCalendar(const CalendarTime& t);

/// Split Julian date -> calendar (inverse of the above; seconds rounded to the nearest nanosecond).
Result<CalendarTime> calendarFromJulianDate(const JulianDate& jd);

/// Parse an ISO-8601 UTC instant "YYYY-MM-DDTHH:MM:SS[.fff]Z" (the 'Z' is required).
Result<CalendarTime> parseIso8601Utc(std::string_view text);

/// Format a calendar time as ISO-8601 with milliseconds and 'Z'.
std::string formatIso8601Utc(const CalendarTime& t);

/// Normalise a split date so that `fraction` is in [0,1) and `day` ends in .5.
JulianDate normalised(const JulianDate& jd) noexcept;

/// Add seconds to a split date (keeps precision: the seconds are added to the fraction).
JulianDate addSeconds(const JulianDate& jd, double seconds) noexcept;

/// Difference a - b in seconds.
double secondsBetween(const JulianDate& a, const JulianDate& b) noexcept;

/// Julian centuries since J2000.0 of a date (in the scale of the date).
double julianCenturiesSinceJ2000(const JulianDate& jd) noexcept;

/// TAI - UTC [s] at a UTC date from the leap-second table. OutOfRange ("jdUtc") before 1972-01-01.
Result<double> taiMinusUtc(const JulianDate& jdUtc);

/// TT - UTC [s] = (TAI - UTC) + 32.184 s.
Result<double> ttMinusUtc(const JulianDate& jdUtc);

/// UTC -> TT as a split Julian date.
Result<JulianDate> ttFromUtc(const JulianDate& jdUtc);

/// UT1 from UTC: identity by documented choice (UT1 = UTC).
inline JulianDate ut1FromUtc(const JulianDate& jdUtc) noexcept { return jdUtc; }

/// Mission time: integer nanoseconds since a scenario epoch given in UTC.
struct MissionEpoch {
  JulianDate jdUtc{};  // the scenario epoch (UTC)
};

/// Julian date (UTC) of a mission time.
JulianDate julianDateAt(const MissionEpoch& epoch, std::int64_t missionTime_ns) noexcept;

/// Mission time [ns] of a UTC date (rounded to the nearest ns). OutOfRange ("jdUtc") beyond +-292 years.
Result<std::int64_t> missionTimeAt(const MissionEpoch& epoch, const JulianDate& jdUtc);

/// Decimal year of a UTC date, as IGRF uses it: year + (day-of-year - 1 + fraction) / days-in-year.
Result<double> decimalYear(const JulianDate& jdUtc);

}  // namespace adcs::astro
