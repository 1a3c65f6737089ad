// Two-line element format check. Column layout: CelesTrak "NORAD Two-Line Element Set Format" (also
// Vallado et al. 2006, "Revisiting Spacetrack Report #3", appendix), 1-based columns as documented there.
#include "adcs/protocol/tle_validator.hpp"

#include <span>

namespace adcs::protocol {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isUpperAlnum(char c) { return isDigit(c) || (c >= 'A' && c <= 'Z'); }

tl::unexpected<TleError> bad(TleErrc code, int line, int column) {
  return tl::unexpected(TleError{code, line, column});
}

// Column ranges [first, last] (1-based, inclusive) and the character class they must hold.
enum class Cls : std::uint8_t {
  Blank,        // ' '
  Digits,       // 0-9 only
  DigitsBlank,  // 0-9 or ' ' (right-justified numbers)
  Decimal,      // digits/blanks with one '.' at a fixed column (given separately)
  SignedImplied,  // " 12345-5" style: sign or blank, 5 digits, sign, digit
  Satnum,       // 5 chars: alpha-5 (first A-Z allowed) then digits, leading blanks allowed
  Class,        // U, C, S
  IntlDesig,    // 8 chars: digits, letters, blanks
  SignedDecimal,  // first derivative: sign/blank, '.', 8 digits  e.g. " .00001234" or "-.00001234"
};

struct Field {
  int first;
  int last;
  Cls cls;
  int dot;  // column of the '.', 0 = none
};

// Line 1 and line 2 field tables (columns 1 and 69 are checked separately).
constexpr Field kLine1[] = {
    {2, 2, Cls::Blank, 0},        {3, 7, Cls::Satnum, 0},         {8, 8, Cls::Class, 0},
    {9, 9, Cls::Blank, 0},        {10, 17, Cls::IntlDesig, 0},    {18, 18, Cls::Blank, 0},
    {19, 32, Cls::Decimal, 24},   {33, 33, Cls::Blank, 0},        {34, 43, Cls::SignedDecimal, 35},
    {44, 44, Cls::Blank, 0},      {45, 52, Cls::SignedImplied, 0}, {53, 53, Cls::Blank, 0},
    {54, 61, Cls::SignedImplied, 0}, {62, 62, Cls::Blank, 0},     {63, 63, Cls::DigitsBlank, 0},
    {64, 64, Cls::Blank, 0},      {65, 68, Cls::DigitsBlank, 0},
};
constexpr Field kLine2[] = {
    {2, 2, Cls::Blank, 0},       {3, 7, Cls::Satnum, 0},       {8, 8, Cls::Blank, 0},
    {9, 16, Cls::Decimal, 12},   {17, 17, Cls::Blank, 0},      {18, 25, Cls::Decimal, 21},
    {26, 26, Cls::Blank, 0},     {27, 33, Cls::Digits, 0},     {34, 34, Cls::Blank, 0},
    {35, 42, Cls::Decimal, 38},  {43, 43, Cls::Blank, 0},      {44, 51, Cls::Decimal, 47},
    {52, 52, Cls::Blank, 0},     {53, 63, Cls::Decimal, 55},   {64, 68, Cls::DigitsBlank, 0},
};

char at(std::string_view s, int col) { return s[static_cast<std::size_t>(col - 1)]; }

// Returns the first offending column or 0.
int checkField(std::string_view s, const Field& f) {
  switch (f.cls) {
    case Cls::Blank:
      for (int c = f.first; c <= f.last; ++c) if (at(s, c) != ' ') return c;
      return 0;
    case Cls::Digits:
      for (int c = f.first; c <= f.last; ++c) if (!isDigit(at(s, c))) return c;
      return 0;
    case Cls::DigitsBlank: {
      bool seenDigit = false;  // right-justified: no blank after a digit
      for (int c = f.first; c <= f.last; ++c) {
        const char ch = at(s, c);
        if (isDigit(ch)) seenDigit = true;
        else if (ch != ' ' || seenDigit) return c;
      }
      return seenDigit ? 0 : f.last;
    }
    case Cls::Decimal: {
      bool digit = false;
      for (int c = f.first; c <= f.last; ++c) {
        const char ch = at(s, c);
        if (c == f.dot) {
          if (ch != '.') return c;
        } else if (isDigit(ch)) {
          digit = true;
        } else if (!(ch == ' ' && c < f.dot)) {
          return c;  // blanks only as leading padding before the point
        }
      }
      return digit ? 0 : f.first;
    }
    case Cls::SignedDecimal: {
      const char sign = at(s, f.first);
      if (sign != ' ' && sign != '-' && sign != '+') return f.first;
      for (int c = f.first + 1; c <= f.last; ++c) {
        const char ch = at(s, c);
        if (c == f.dot ? ch != '.' : !isDigit(ch)) return c;
      }
      return 0;
    }
    case Cls::SignedImplied: {
      // col f.first: sign or blank; 5 mantissa digits; exponent sign; exponent digit.
      const char sign = at(s, f.first);
      if (sign != ' ' && sign != '-' && sign != '+') return f.first;
      for (int c = f.first + 1; c <= f.first + 5; ++c) if (!isDigit(at(s, c))) return c;
      const char esign = at(s, f.first + 6);
      if (esign != '-' && esign != '+' && esign != '0' && esign != ' ') return f.first + 6;
      if (!isDigit(at(s, f.first + 7))) return f.first + 7;
      return 0;
    }
    case Cls::Satnum: {
      // Alpha-5: first character may be A-Z (excluding I and O), then 4 digits; or right-justified digits.
      const char first = at(s, f.first);
      const bool alpha = first >= 'A' && first <= 'Z' && first != 'I' && first != 'O';
      if (!alpha && !isDigit(first) && first != ' ') return f.first;
      bool seenDigit = alpha || isDigit(first);
      for (int c = f.first + 1; c <= f.last; ++c) {
        const char ch = at(s, c);
        if (isDigit(ch)) seenDigit = true;
        else if (ch != ' ' || seenDigit) return c;
      }
      return seenDigit ? 0 : f.last;
    }
    case Cls::Class: {
      const char ch = at(s, f.first);
      return (ch == 'U' || ch == 'C' || ch == 'S') ? 0 : f.first;
    }
    case Cls::IntlDesig:
      for (int c = f.first; c <= f.last; ++c) {
        const char ch = at(s, c);
        if (!isUpperAlnum(ch) && ch != ' ') return c;
      }
      return 0;
  }
  return f.first;
}

}  // namespace

std::string_view toString(TleErrc e) {
  switch (e) {
    case TleErrc::WrongLength: return "wrong_length";
    case TleErrc::BadLineNumber: return "bad_line_number";
    case TleErrc::BadFormat: return "bad_format";
    case TleErrc::BadChecksum: return "bad_checksum";
    case TleErrc::CatalogMismatch: return "catalog_mismatch";
    case TleErrc::BadSeparator: return "bad_separator";
  }
  return "unknown";
}

int tleChecksum(std::string_view line) {
  if (line.size() < 68) return -1;
  int sum = 0;
  for (std::size_t i = 0; i < 68; ++i) {
    const char c = line[i];
    if (isDigit(c)) sum += c - '0';
    else if (c == '-') sum += 1;
  }
  return sum % 10;
}

// The line exactly as given: no terminator stripped (a stray CR makes it 70 characters long).
static tl::expected<void, TleError> validateExactLine(std::string_view line, int lineNumber) {
  if (line.size() != 69) return bad(TleErrc::WrongLength, lineNumber, 0);
  if (lineNumber != 1 && lineNumber != 2) return bad(TleErrc::BadLineNumber, lineNumber, 1);
  if (at(line, 1) != static_cast<char>('0' + lineNumber)) return bad(TleErrc::BadLineNumber, lineNumber, 1);
  const auto fields = lineNumber == 1 ? std::span<const Field>(kLine1) : std::span<const Field>(kLine2);
  for (const Field& f : fields) {
    if (const int col = checkField(line, f); col != 0) return bad(TleErrc::BadFormat, lineNumber, col);
  }
  const char ck = at(line, 69);
  if (!isDigit(ck)) return bad(TleErrc::BadFormat, lineNumber, 69);
  if (ck - '0' != tleChecksum(line)) return bad(TleErrc::BadChecksum, lineNumber, 69);
  return {};
}

tl::expected<void, TleError> validateTleLine(std::string_view line, int lineNumber) {
  // One CR of a CRLF terminator is tolerated; a second one is part of the line and fails its length.
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return validateExactLine(line, lineNumber);
}

tl::expected<TleLines, TleError> validateTlePair(std::string_view text) {
  const auto nl = text.find('\n');
  if (nl == std::string_view::npos) return bad(TleErrc::BadSeparator, 0, 0);
  std::string_view l1 = text.substr(0, nl);
  std::string_view rest = text.substr(nl + 1);
  if (!rest.empty() && rest.back() == '\n') rest.remove_suffix(1);
  if (rest.find('\n') != std::string_view::npos) return bad(TleErrc::BadSeparator, 0, 0);
  if (!l1.empty() && l1.back() == '\r') l1.remove_suffix(1);
  if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
  // The CRs were stripped above, once per line: the returned lines are the validated 69 characters
  // (fuzz finding: "...\r\r\n" once returned a 70-character line 2).
  if (auto r = validateExactLine(l1, 1); !r) return tl::unexpected(r.error());
  if (auto r = validateExactLine(rest, 2); !r) return tl::unexpected(r.error());
  if (l1.substr(2, 5) != rest.substr(2, 5)) return bad(TleErrc::CatalogMismatch, 2, 3);
  return TleLines{l1, rest};
}

}  // namespace adcs::protocol
