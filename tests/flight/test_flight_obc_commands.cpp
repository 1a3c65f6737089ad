// flight/core obc_commands: the ICD profile -> pointing command, a TLE's epoch and the mission time of
// the OBC's UTC (moved from flight/app).
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/flight/obc_commands.hpp"

namespace {
namespace f = adcs::flight;

TEST(FlightObcCommands, ProfilesWithoutPointingAreAcceptedWithoutCommand) {
  for (int id : {0, 1}) {
    const auto d = f::profileCommandFromIcd(id, {0.0, 1.0, 0.0, 0.0});
    EXPECT_FALSE(d.refused);
    EXPECT_FALSE(d.command.has_value());
  }
  EXPECT_TRUE(f::profileCommandFromIcd(3, {1.0, 0.0, 0.0, 0.0}).refused);
}

TEST(FlightObcCommands, IdentityIsNadirAndRotationsAboutOrbitYZAreOffNadir) {
  auto d = f::profileCommandFromIcd(2, {2.0, 0.0, 0.0, 0.0});  // not normalised: normalised here
  ASSERT_TRUE(d.command.has_value());
  EXPECT_EQ(d.command->profile, f::Profile::Nadir);
  const double h = 0.1;  // 0.2 rad about orbit Z (roll), then about Y (pitch)
  d = f::profileCommandFromIcd(2, {std::cos(h), 0.0, 0.0, std::sin(h)});
  ASSERT_TRUE(d.command.has_value());
  EXPECT_EQ(d.command->profile, f::Profile::OffNadir);
  EXPECT_NEAR(d.command->offNadirRoll_rad, 0.2, 1e-12);
  EXPECT_NEAR(d.command->offNadirPitch_rad, 0.0, 1e-12);
  d = f::profileCommandFromIcd(2, {std::cos(h), 0.0, std::sin(h), 0.0});
  ASSERT_TRUE(d.command.has_value());
  EXPECT_NEAR(d.command->offNadirPitch_rad, 0.2, 1e-12);
  EXPECT_TRUE(f::profileCommandFromIcd(2, {std::cos(h), std::sin(h), 0.0, 0.0}).refused);  // roll about orbit X
}

TEST(FlightObcCommands, TleEpochInUnixMilliseconds) {
  // 23183.00000000 = 2023 day 183 = 2023-07-02T00:00Z = 1688256000 s (independent: date -u -d 2023-07-02 +%s).
  const auto e = f::tleEpochUnix_ms("1 69696U 16025E   23183.00000000  .00002000  00000-0  49111-4 0  6963",
                                    "2 69696  97.3759 191.5890 0001000   0.0000   0.0000 15.24261762696964");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(*e, 1'688'256'000'000);
  EXPECT_FALSE(f::tleEpochUnix_ms("garbage", "lines").has_value());
}
TEST(FlightObcCommands, MissionTimeSplitsTheEpochAsAJulianDate) {
  // 1970-01-01T00:00Z is JD 2440587.5 (Meeus, Astronomical Algorithms, ch. 7).
  auto t = f::missionTimeFromUtc(0, 1'500'000'000);
  EXPECT_EQ(t.sinceEpoch_ns, 1'500'000'000);
  EXPECT_EQ(t.epochJdUtcDay, 2440587.5);
  EXPECT_EQ(t.epochJdUtcFraction, 0.0);
  // 2023-07-02T18:00Z = 1688320800 s (date -u -d '2023-07-02 18:00' +%s): JD 2460128.25, split 2460127.5 + 0.75.
  const std::int64_t epoch = 1'688'320'800LL * 1'000'000'000LL;
  t = f::missionTimeFromUtc(epoch, epoch - 2'000'000'000);  // a UTC before the epoch: negative
  EXPECT_EQ(t.sinceEpoch_ns, -2'000'000'000);
  EXPECT_EQ(t.epochJdUtcDay, 2460127.5);
  EXPECT_DOUBLE_EQ(t.epochJdUtcFraction, 0.75);
}
}  // namespace
