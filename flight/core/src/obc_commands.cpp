#include "adcs/flight/obc_commands.hpp"

#include <cmath>

#include "adcs/astro/tle.hpp"
#include "adcs/flight/attitude.hpp"

namespace adcs::flight {

ProfileDecision profileCommandFromIcd(int profileId, const std::array<double, 4>& q_RO) {
  ProfileDecision d;
  if (profileId == 0 || profileId == 1) return d;
  if (profileId != 2) {
    d.refused = true;
    return d;
  }
  const Quat q = normalized(Quat{q_RO[0], q_RO[1], q_RO[2], q_RO[3]});
  const Vec3 phi = toRotationVector(q);
  ProfileCommand cmd;
  if (phi.norm() < 1e-6) {
    cmd.profile = Profile::Nadir;
  } else {
    if (std::abs(phi.x()) > 1e-3) {
      d.refused = true;
      return d;
    }
    cmd.profile = Profile::OffNadir;
    cmd.offNadirRoll_rad = phi.z();
    cmd.offNadirPitch_rad = phi.y();
  }
  d.command = cmd;
  return d;
}

std::optional<std::int64_t> tleEpochUnix_ms(std::string_view line1, std::string_view line2) {
  auto tle = adcs::astro::parseTle(line1, line2);
  if (!tle) return std::nullopt;
  const double days = (tle->epochUtc.day - 2440587.5) + tle->epochUtc.fraction;
  return static_cast<std::int64_t>(std::llround(days * 86'400'000.0));
}

MissionTime missionTimeFromUtc(std::int64_t epochUtc_ns, std::int64_t utc_ns) {
  constexpr std::int64_t kNsPerDay = 86'400'000'000'000;
  MissionTime t;
  t.sinceEpoch_ns = utc_ns - epochUtc_ns;
  const std::int64_t days = epochUtc_ns / kNsPerDay;
  const std::int64_t rem = epochUtc_ns - days * kNsPerDay;
  t.epochJdUtcDay = 2440587.5 + static_cast<double>(days);
  t.epochJdUtcFraction = static_cast<double>(rem) / (86400.0 * 1e9);
  return t;
}

}  // namespace adcs::flight
