#pragma once
// What the OBC's object-dictionary commands mean to the flight software (moved out of flight/app, issue
// 15: the app holds no algorithms): the ICD attitude profile + desired attitude q_RO -> a pointing
// command, a TLE pair -> its epoch, and the OBC's UTC (TIME frame, 0x2130 time set) -> mission time.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "adcs/flight/cycle_io.hpp"

namespace adcs::flight {

// ICD profiles (OD 0x2010 sub 1): 0 S-01 stand-by and 1 D-01 detumbling carry no pointing (nullopt,
// accepted); 2 N-01 nadir with q_RO = (w, x, y, z) relative to the orbit frame (normalised here):
// identity (rotation < 1e-6 rad) = Nadir; a rotation about orbit Y/Z only = OffNadir (ADC-6: roll about
// Z, pitch about Y). Anything else (a roll about orbit X beyond 1e-3 rad, an unknown id) is refused.
struct ProfileDecision {
  bool refused = false;
  std::optional<ProfileCommand> command;  // set for profile 2
};
ProfileDecision profileCommandFromIcd(int profileId, const std::array<double, 4>& q_RO);

// Epoch of a TLE pair as UTC ms since 1970-01-01 (JD 2440587.5); nullopt when the pair does not parse.
std::optional<std::int64_t> tleEpochUnix_ms(std::string_view line1, std::string_view line2);

// The mission time of UTC `utc_ns` for a mission whose epoch is `epochUtc_ns` (both ns since
// 1970-01-01 UTC, POSIX): time since the epoch, and the epoch as a Julian date split like
// astro::JulianDate (whole day ending in .5, JD 2440587.5 = 1970-01-01T00:00Z, + fraction of a day).
// Pre-1970 epochs are not used by the ICD (the split then rounds the day towards 1970).
MissionTime missionTimeFromUtc(std::int64_t epochUtc_ns, std::int64_t utc_ns);

}  // namespace adcs::flight
