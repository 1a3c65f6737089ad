// TLE parsing: column rules, checksums, typed errors naming the field, verification-file format.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "adcs/astro/tle.hpp"

namespace {

using namespace adcs::astro;

const std::string kL1 = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
const std::string kL2 = "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";

TEST(Tle, ParsesEveryFieldByColumn) {
  auto t = parseTle(kL1, kL2);
  ASSERT_TRUE(t) << t.error().field << ": " << t.error().message;
  EXPECT_EQ(t->satnum, "00005");
  EXPECT_EQ(t->classification, 'U');
  EXPECT_EQ(t->intlDesignator, "58002B");
  EXPECT_EQ(t->epochYear, 2000);
  EXPECT_DOUBLE_EQ(t->epochDayOfYear, 179.78495062);
  EXPECT_DOUBLE_EQ(t->ndot, 0.00000023);
  EXPECT_DOUBLE_EQ(t->nddot, 0.0);
  EXPECT_DOUBLE_EQ(t->bstar, 0.28098e-4);
  EXPECT_EQ(t->ephemerisType, 0);
  EXPECT_EQ(t->elementSetNumber, 475);
  EXPECT_DOUBLE_EQ(t->inclination_deg, 34.2682);
  EXPECT_DOUBLE_EQ(t->raan_deg, 348.7242);
  EXPECT_DOUBLE_EQ(t->eccentricity, 0.1859667);
  EXPECT_DOUBLE_EQ(t->argPerigee_deg, 331.7664);
  EXPECT_DOUBLE_EQ(t->meanAnomaly_deg, 19.3264);
  EXPECT_DOUBLE_EQ(t->meanMotion_revPerDay, 10.82419157);
  EXPECT_EQ(t->revolutionNumber, 41366);
  // Epoch 2000 day 179.78495062 = 2000-06-27 18:50:19.7336 UTC (Vallado's output header times
  // of this case are epoch + tsince, e.g. 2000-06-28 00:50:19.733571 at 360 min).
  auto cal = calendarFromJulianDate(t->epochUtc);
  ASSERT_TRUE(cal);
  EXPECT_EQ(cal->month, 6);
  EXPECT_EQ(cal->dayOfMonth, 27);
  EXPECT_EQ(cal->hour, 18);
  EXPECT_EQ(cal->minute, 50);
  EXPECT_NEAR(cal->second, 19.733568, 1e-5);
}

TEST(Tle, TwoDigitYearPivotAndNegativeExponents) {
  auto t = parseTle("1 16925U 86065D   06151.67415771  .02550794 -30915-6  18784-3 0  4486",
                    "2 16925  62.0906 295.0239 5596327 245.1593  47.9690  4.88511875148616");
  ASSERT_TRUE(t) << t.error().field;
  EXPECT_EQ(t->epochYear, 2006);
  EXPECT_DOUBLE_EQ(t->nddot, -0.30915e-6);
  EXPECT_DOUBLE_EQ(t->bstar, 0.18784e-3);
  auto old = parseTle("1 11801U          80230.29629788  .01431103  00000-0  14311-1      13",
                      "2 11801  46.7916 230.4354 7318036  47.4722  10.4117  2.28537848    13",
                      TleParseOptions{false});
  ASSERT_TRUE(old) << old.error().field;
  EXPECT_EQ(old->epochYear, 1980);
  EXPECT_EQ(old->intlDesignator, "");
  EXPECT_DOUBLE_EQ(old->bstar, 0.14311e-1);
}

TEST(Tle, ChecksumMismatchNamesTheLine) {
  std::string l1 = kL1;
  l1[20] = '2';  // change one digit of the epoch day column
  auto t = parseTle(l1, kL2);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, ErrorCode::ChecksumError);
  EXPECT_EQ(t.error().field, "line1.checksum");
  std::string l2 = kL2;
  l2[68] = '0';
  auto t2 = parseTle(kL1, l2);
  ASSERT_FALSE(t2);
  EXPECT_EQ(t2.error().field, "line2.checksum");
}

TEST(Tle, MalformedFieldsAreNamed) {
  const TleParseOptions noSum{false};
  struct Case {
    std::string l1, l2, field;
  };
  std::string e = kL2;
  e.replace(26, 7, "18596x7");
  std::string sat = kL2;
  sat.replace(2, 5, "00006");
  std::string bs = kL1;
  bs.replace(53, 8, " 2809?-4");
  std::string inc = kL2;
  inc.replace(8, 8, "194.2682");
  std::string mm = kL2;
  mm.replace(52, 11, " 0.00000000");
  std::string ep = kL1;
  ep.replace(20, 12, "400.00000000");
  const Case cases[] = {
      {kL1, e, "line2.eccentricity"},      {kL1, sat, "line2.satnum"},
      {bs, kL2, "line1.bstar"},            {kL1, inc, "line2.inclination"},
      {kL1, mm, "line2.meanMotion"},       {ep, kL2, "line1.epochDay"},
      {kL1.substr(0, 40), kL2, "line1"},   {kL2, kL2, "line1.lineNumber"},
  };
  for (const auto& c : cases) {
    auto t = parseTle(c.l1, c.l2, noSum);
    ASSERT_FALSE(t) << c.field;
    EXPECT_EQ(t.error().field, c.field);
    EXPECT_FALSE(t.error().message.empty());
  }
}

TEST(Tle, JnanamSeedTleNeedsColumnAlignment) {
  // The JNANAM design document ("Orbit Propagator", SSO TLE, 500 km, LTAN 6) prints the set with
  // collapsed spaces; as printed it is not a valid TLE. docs/astro.md gives the column-aligned set
  // with recomputed checksums, which parses.
  auto asPrinted = parseTle("1 69696U 16025E 23183.00000000 .00002000 00000-0 49111-4 0 6969",
                            "2 69696 97.3759 191.5890 0001000 00.0000 000.0000 15.24261762696969");
  EXPECT_FALSE(asPrinted);
  auto aligned = parseTle("1 69696U 16025E   23183.00000000  .00002000  00000-0  49111-4 0  6963",
                          "2 69696  97.3759 191.5890 0001000   0.0000   0.0000 15.24261762696964");
  ASSERT_TRUE(aligned) << aligned.error().field;
  EXPECT_DOUBLE_EQ(aligned->inclination_deg, 97.3759);
  EXPECT_DOUBLE_EQ(aligned->bstar, 0.49111e-4);
  EXPECT_EQ(aligned->epochYear, 2023);
}

TEST(Tle, VerificationFileFormat) {
  std::ifstream in(std::string(ADCS_TEST_DATA_DIR) + "/sgp4/SGP4-VER.TLE");
  std::stringstream ss;
  ss << in.rdbuf();
  auto cases = parseVerificationFile(ss.str());
  ASSERT_TRUE(cases) << cases.error().field;
  ASSERT_EQ(cases->size(), 33u);
  EXPECT_EQ((*cases)[1].tle.satnum, "04632");
  EXPECT_DOUBLE_EQ((*cases)[1].startMinutes, -5184.0);
  EXPECT_DOUBLE_EQ((*cases)[1].stopMinutes, -4896.0);
  EXPECT_DOUBLE_EQ((*cases)[1].stepMinutes, 120.0);
  EXPECT_DOUBLE_EQ(cases->back().startMinutes, 1844000.0);
  auto bad = parseVerificationFile("1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753\n" + kL2 + "  0.0 x\n");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "line 2: start/stop/step");
}

}  // namespace
