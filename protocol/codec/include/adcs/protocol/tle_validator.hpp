#pragma once
// Two-line element set validator (column format and checksum) used before an uploaded TLE replaces
// the active one (OD 0x3100). Standard library only. Does not parse the elements into numbers beyond
// what the format check needs: adcs::astro owns TLE parsing and SGP4.
//
// Format: NORAD/CelesTrak two-line format, 69 columns per line; column 69 is the modulo-10 checksum of
// columns 1..68 (digits count their value, '-' counts 1, everything else 0).
#include <cstdint>
#include <string_view>

#include <tl/expected.hpp>

namespace adcs::protocol {

enum class TleErrc : std::uint8_t {
  WrongLength,      // a line is not 69 characters (after stripping a trailing '\r')
  BadLineNumber,    // column 1 is not '1' / '2'
  BadFormat,        // a column does not match the format (column reported)
  BadChecksum,      // column 69 differs from the computed checksum
  CatalogMismatch,  // the two lines carry different satellite numbers
  BadSeparator,     // the pair is not "line1\nline2" with an optional final newline
};
std::string_view toString(TleErrc e);

struct TleError {
  TleErrc code = TleErrc::BadFormat;
  int line = 0;    // 1 or 2 (0 for pair-level errors)
  int column = 0;  // 1-based column, 0 when not column specific
  friend bool operator==(const TleError&, const TleError&) = default;
};

struct TleLines {
  std::string_view line1;
  std::string_view line2;
};

// Checksum of columns 1..68 (line must have at least 68 characters, else -1).
int tleChecksum(std::string_view line);
tl::expected<void, TleError> validateTleLine(std::string_view line, int lineNumber);
// "line1\nline2", "line1\r\nline2", with or without a trailing newline.
tl::expected<TleLines, TleError> validateTlePair(std::string_view text);

}  // namespace adcs::protocol
