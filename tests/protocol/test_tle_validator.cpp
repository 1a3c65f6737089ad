// TLE format/checksum validator against published element sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "adcs/protocol/tle_validator.hpp"

namespace adcs::protocol {
namespace {

// The ISS example of the two-line format description (Wikipedia "Two-line element set" / CelesTrak).
const std::string kIss1 = "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927";
const std::string kIss2 = "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537";

TEST(ProtocolTle, PublishedExampleIsValid) {
  EXPECT_EQ(tleChecksum(kIss1), 7);
  EXPECT_EQ(tleChecksum(kIss2), 7);
  EXPECT_TRUE(validateTleLine(kIss1, 1).has_value());
  EXPECT_TRUE(validateTleLine(kIss2, 2).has_value());
  const std::string text = kIss1 + "\n" + kIss2 + "\n";
  auto pair = validateTlePair(text);
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->line1, kIss1);
  EXPECT_TRUE(validateTlePair(kIss1 + "\r\n" + kIss2).has_value());
}

// Fuzz regression (fuzz_protocol_text, CI of fd5036c): a doubled CR before the LF. The pair validator
// once stripped one CR itself and let the line validator strip the second, returning a 70-character
// line. One CR per line is a CRLF terminator; a second is part of the line and fails its length.
TEST(ProtocolTle, DoubledCarriageReturnIsWrongLengthNotAValidLine) {
  const auto crcr2 = validateTlePair(kIss1 + "\n" + kIss2 + "\r\r\n");
  ASSERT_FALSE(crcr2.has_value());
  EXPECT_EQ(crcr2.error(), (TleError{TleErrc::WrongLength, 2, 0}));
  const auto crcr1 = validateTlePair(kIss1 + "\r\r\n" + kIss2);
  ASSERT_FALSE(crcr1.has_value());
  EXPECT_EQ(crcr1.error(), (TleError{TleErrc::WrongLength, 1, 0}));
  const auto crlf = validateTlePair(kIss1 + "\r\n" + kIss2 + "\r\n");
  ASSERT_TRUE(crlf.has_value());
  EXPECT_EQ(crlf->line1.size(), 69U);
  EXPECT_EQ(crlf->line2.size(), 69U);
}

TEST(ProtocolTle, Sgp4VerificationSetValidExceptItsHandEditedCases) {
  // Vallado et al. 2006 SGP4-VER.TLE (tests/data/sgp4): columns 1..69 are standard TLE lines; the
  // file appends start/stop/step after column 69, which we cut. Four cases of that file are edited
  // by hand and so must NOT validate: 11801 (the original STR#3 SDP4 case, with blank international
  // designator, ephemeris type and element number columns) and 33333..33335 (the "check error code"
  // cases, elements changed without updating the checksums).
  const std::vector<std::string> kEdited = {"11801", "33333", "33334", "33335"};
  std::ifstream in(std::string(ADCS_TEST_DATA_DIR) + "/sgp4/SGP4-VER.TLE");
  ASSERT_TRUE(in.good());
  std::string line;
  std::string l1;
  int pairs = 0;
  int rejected = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = line.substr(0, 69);
    if (line[0] == '1') {
      l1 = line;
      continue;
    }
    const std::string text = l1 + "\n" + line;
    auto r = validateTlePair(text);
    const std::string satnum = line.substr(2, 5);
    if (std::find(kEdited.begin(), kEdited.end(), satnum) != kEdited.end()) {
      EXPECT_FALSE(r.has_value()) << satnum;
      ++rejected;
      continue;
    }
    EXPECT_TRUE(r.has_value()) << l1 << "\n" << line << "\n -> " << (r ? "" : toString(r.error().code))
                               << " line " << (r ? 0 : r.error().line) << " col " << (r ? 0 : r.error().column);
    ++pairs;
  }
  EXPECT_EQ(pairs, 29);  // 33 pairs in the file
  EXPECT_EQ(rejected, 4);
}

TEST(ProtocolTle, BadChecksumIsRejected) {
  std::string bad = kIss1;
  bad[68] = '8';
  const auto r = validateTleLine(bad, 1);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), (TleError{TleErrc::BadChecksum, 1, 69}));
  EXPECT_EQ(validateTlePair(bad + "\n" + kIss2).error().code, TleErrc::BadChecksum);
  // A changed digit elsewhere with the old checksum is caught too.
  std::string edited = kIss2;
  edited[10] = '2';  // inclination 52.6416
  EXPECT_EQ(validateTleLine(edited, 2).error().code, TleErrc::BadChecksum);
}

TEST(ProtocolTle, FormatErrorsNameTheColumn) {
  std::string s = kIss1;
  s[23] = ',';  // epoch decimal point (column 24)
  EXPECT_EQ(validateTleLine(s, 1).error(), (TleError{TleErrc::BadFormat, 1, 24}));
  s = kIss1;
  s[7] = 'X';  // classification (column 8)
  EXPECT_EQ(validateTleLine(s, 1).error(), (TleError{TleErrc::BadFormat, 1, 8}));
  s = kIss2;
  s[26] = 'a';  // eccentricity (column 27)
  EXPECT_EQ(validateTleLine(s, 2).error(), (TleError{TleErrc::BadFormat, 2, 27}));
  s = kIss2;
  s[1] = '0';  // column 2 blank
  EXPECT_EQ(validateTleLine(s, 2).error(), (TleError{TleErrc::BadFormat, 2, 2}));
}

TEST(ProtocolTle, StructuralErrors) {
  EXPECT_EQ(validateTleLine(kIss1.substr(0, 68), 1).error().code, TleErrc::WrongLength);
  EXPECT_EQ(validateTleLine(kIss1 + " ", 1).error().code, TleErrc::WrongLength);
  EXPECT_EQ(validateTleLine(kIss1, 2).error().code, TleErrc::BadLineNumber);
  EXPECT_EQ(validateTlePair(kIss2 + "\n" + kIss1).error().code, TleErrc::BadLineNumber);
  EXPECT_EQ(validateTlePair(kIss1 + kIss2).error().code, TleErrc::BadSeparator);
  EXPECT_EQ(validateTlePair(kIss1 + "\n" + kIss2 + "\n\n").error().code, TleErrc::BadSeparator);
  EXPECT_EQ(validateTlePair("").error().code, TleErrc::BadSeparator);
  // Satellite numbers differ (checksums fixed up so only the mismatch remains).
  std::string other = kIss2;
  other[6] = '5';  // 25545
  other[68] = static_cast<char>('0' + tleChecksum(other));
  EXPECT_EQ(validateTlePair(kIss1 + "\n" + other).error().code, TleErrc::CatalogMismatch);
}

}  // namespace
}  // namespace adcs::protocol
