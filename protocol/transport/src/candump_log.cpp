#include "adcs/protocol/transport/candump_log.hpp"

#include <array>
#include <cstdio>
#include <string>

namespace adcs::protocol::transport {

namespace {

constexpr std::uint32_t kErrFlag = 0x2000'0000u;  // CAN_ERR_FLAG
constexpr std::uint32_t kIdBits = 0x1FFF'FFFFu;   // CAN_EFF_MASK == CAN_ERR_MASK
constexpr char kHex[] = "0123456789ABCDEF";

int nibble(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

tl::unexpected<LogError> fail(LogErrc code, std::string message) {
  return tl::unexpected(LogError{code, 0, std::move(message)});
}

void putHex(std::string& out, std::uint32_t value, int digits) {
  for (int i = digits - 1; i >= 0; --i) out.push_back(kHex[(value >> (4 * i)) & 0xFu]);
}

}  // namespace

// can-utils lib.c sprint_canframe() spelling for classic CAN frames.
std::string formatFrame(const CanFrame& f) {
  std::string out;
  out.reserve(32);
  if (f.error) {
    putHex(out, (f.id & kIdBits) | kErrFlag, 8);
  } else if (f.extended) {
    putHex(out, f.id & kIdBits, 8);
  } else {
    putHex(out, f.id & 0x7FFu, 3);
  }
  out.push_back('#');
  const unsigned len = f.dlc > 8 ? 8u : f.dlc;
  if (f.rtr && !f.error) {
    out.push_back('R');
    if (len > 0) out.push_back(kHex[len]);  // lib.c prints a non-zero RTR DLC as one digit
    return out;
  }
  for (unsigned i = 0; i < len; ++i) putHex(out, f.data[i], 2);
  if (f.dlc > 8) {
    out.push_back('_');
    out.push_back(kHex[f.dlc & 0xFu]);
  }
  return out;
}

std::string formatLogLine(const LogRecord& r) {
  const std::int64_t ns = r.timestamp_ns < 0 ? 0 : r.timestamp_ns;
  char stamp[40];
  std::snprintf(stamp, sizeof(stamp), "(%010lld.%06lld) ", static_cast<long long>(ns / 1'000'000'000),
                static_cast<long long>((ns % 1'000'000'000) / 1000));
  return std::string(stamp) + r.interface + " " + formatFrame(r.frame);
}

tl::expected<CanFrame, LogError> parseFrame(std::string_view s) {
  CanFrame f;
  const auto hash = s.find('#');
  if (hash == std::string_view::npos) return fail(LogErrc::BadId, "no '#' after the CAN id");
  if (hash != 3 && hash != 8) return fail(LogErrc::BadId, "CAN id must have 3 (standard) or 8 (extended) hex digits");
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = nibble(s[i]);
    if (v < 0) return fail(LogErrc::BadId, "CAN id is not hexadecimal");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  if (hash == 3) {
    if (id > 0x7FFu) return fail(LogErrc::BadId, "standard id beyond 0x7FF");
    f.id = id;
  } else if (id & kErrFlag) {
    if (id & ~(kErrFlag | kIdBits)) return fail(LogErrc::BadId, "error frame id with EFF/RTR bits");
    f.error = true;
    f.id = id & kIdBits;
  } else {
    if (id > kIdBits) return fail(LogErrc::BadId, "extended id beyond 29 bits");
    f.extended = true;
    f.id = id;
  }
  std::string_view d = s.substr(hash + 1);
  if (!d.empty() && d.front() == '#') return fail(LogErrc::CanFdNotSupported, "CAN FD frame (##) not supported");
  if (!d.empty() && (d.front() == 'R' || d.front() == 'r')) {
    if (f.error) return fail(LogErrc::BadData, "error frame marked RTR");
    f.rtr = true;
    if (d.size() == 2) {
      const int v = nibble(d[1]);
      if (v < 0 || v > 8) return fail(LogErrc::BadData, "RTR DLC must be one digit 0..8");
      f.dlc = static_cast<std::uint8_t>(v);
    } else if (d.size() > 2) {
      return fail(LogErrc::BadData, "junk after RTR");
    }
    return f;
  }
  unsigned len = 0;
  std::size_t i = 0;
  while (i < d.size()) {
    if (d[i] == '.') {  // lib.c accepts '.' between bytes
      ++i;
      continue;
    }
    if (d[i] == '_') break;
    if (len == 8) return fail(LogErrc::BadData, "more than 8 data bytes");
    if (i + 1 >= d.size()) return fail(LogErrc::BadData, "odd number of hex digits");
    const int hi = nibble(d[i]);
    const int lo = nibble(d[i + 1]);
    if (hi < 0 || lo < 0) return fail(LogErrc::BadData, "data is not hexadecimal");
    f.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.dlc = static_cast<std::uint8_t>(len);
  if (i < d.size()) {  // "_X": DLC 9..15 of a frame carrying 8 bytes
    const int v = (d.size() == i + 2) ? nibble(d[i + 1]) : -1;
    if (len != 8 || v < 9) return fail(LogErrc::BadData, "'_X' DLC suffix needs 8 data bytes and X in 9..F");
    f.dlc = static_cast<std::uint8_t>(v);
  }
  return f;
}

tl::expected<LogRecord, LogError> parseLogLine(std::string_view line) {
  auto isBlank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!line.empty() && isBlank(line.front())) line.remove_prefix(1);
  while (!line.empty() && isBlank(line.back())) line.remove_suffix(1);
  if (line.empty()) return fail(LogErrc::Empty, "empty line");
  LogRecord r;
  // "(SEC.FRACTION)"
  if (line.front() != '(') return fail(LogErrc::BadTimestamp, "line does not start with '(' timestamp");
  const auto close = line.find(')');
  if (close == std::string_view::npos) return fail(LogErrc::BadTimestamp, "no ')' after the timestamp");
  const std::string_view ts = line.substr(1, close - 1);
  const auto dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == ts.size() || ts.size() - dot - 1 > 9 || dot > 12) {
    return fail(LogErrc::BadTimestamp, "timestamp must be SECONDS.FRACTION");
  }
  std::int64_t sec = 0;
  std::int64_t frac = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (ts[i] < '0' || ts[i] > '9') return fail(LogErrc::BadTimestamp, "timestamp seconds are not decimal");
    sec = sec * 10 + (ts[i] - '0');
  }
  std::size_t digits = 0;
  for (std::size_t i = dot + 1; i < ts.size(); ++i, ++digits) {
    if (ts[i] < '0' || ts[i] > '9') return fail(LogErrc::BadTimestamp, "timestamp fraction is not decimal");
    frac = frac * 10 + (ts[i] - '0');
  }
  for (; digits < 9; ++digits) frac *= 10;
  r.timestamp_ns = sec * 1'000'000'000 + frac;
  // " IFACE FRAME [trailing fields]"
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || !isBlank(rest.front())) return fail(LogErrc::BadInterface, "no blank after the timestamp");
  while (!rest.empty() && isBlank(rest.front())) rest.remove_prefix(1);
  const auto sp = rest.find_first_of(" \t");
  if (sp == std::string_view::npos) return fail(LogErrc::BadInterface, "no frame after the interface name");
  const std::string_view iface = rest.substr(0, sp);
  if (iface.size() > 15) return fail(LogErrc::BadInterface, "interface name longer than 15 characters");
  r.interface = std::string(iface);
  rest = rest.substr(sp);
  while (!rest.empty() && isBlank(rest.front())) rest.remove_prefix(1);
  const auto end = rest.find_first_of(" \t");
  auto frame = parseFrame(rest.substr(0, end));
  if (!frame) return tl::unexpected(frame.error());
  r.frame = *frame;
  return r;
}

void CandumpLogWriter::write(const LogRecord& record) {
  *out_ << formatLogLine(record) << '\n';
  ++written_;
}

void CandumpLogWriter::write(std::int64_t timestamp_ns, std::string_view interface, const CanFrame& frame) {
  write(LogRecord{timestamp_ns, std::string(interface), frame});
}

std::optional<tl::expected<LogRecord, LogError>> CandumpLogReader::next() {
  std::string line;
  while (std::getline(*in_, line)) {
    ++line_;
    std::string_view v(line);
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    if (v.empty() || v == "\r" || v.front() == '#') continue;
    auto r = parseLogLine(v);
    if (!r) {
      LogError e = r.error();
      e.lineNumber = line_;
      return tl::expected<LogRecord, LogError>(tl::unexpected(e));
    }
    return tl::expected<LogRecord, LogError>(std::move(*r));
  }
  return std::nullopt;
}

}  // namespace adcs::protocol::transport
