// can-utils text forms of a frame (lib.c parse_canframe / sprint_canframe conventions, classic CAN).
#include "adcs/protocol/frame_text.hpp"

#include <charconv>
#include <cstdio>

namespace adcs::protocol {
namespace {

constexpr std::uint32_t kCanErrFlag = 0x2000'0000u;  // linux/can.h CAN_ERR_FLAG
constexpr std::uint32_t kCanErrMask = 0x1FFF'FFFFu;

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

tl::expected<CanFrame, FrameTextErrc> parseBare(std::string_view s) {
  const auto hash = s.find('#');
  if (hash == std::string_view::npos) return tl::unexpected(FrameTextErrc::BadId);
  const std::string_view idText = s.substr(0, hash);
  std::string_view rest = s.substr(hash + 1);
  if (!rest.empty() && rest.front() == '#') return tl::unexpected(FrameTextErrc::CanFdNotSupported);
  if (idText.size() != 3 && idText.size() != 8) return tl::unexpected(FrameTextErrc::BadId);
  std::uint32_t id = 0;
  for (char c : idText) {
    const int v = hexValue(c);
    if (v < 0) return tl::unexpected(FrameTextErrc::BadId);
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  CanFrame f;
  if (idText.size() == 3) {
    if (id > CanFrame::kMaxStandardId) return tl::unexpected(FrameTextErrc::BadId);
    f.id = id;
  } else {
    if ((id & kCanErrFlag) != 0) {
      f.error = true;
      f.id = id & kCanErrMask;
    } else {
      if (id > CanFrame::kMaxExtendedId) return tl::unexpected(FrameTextErrc::BadId);
      f.extended = true;
      f.id = id;
    }
  }
  if (!rest.empty() && (rest.front() == 'R' || rest.front() == 'r')) {
    f.rtr = true;
    rest.remove_prefix(1);
    if (rest.size() == 1) {
      const int v = hexValue(rest.front());
      if (v < 0 || v > 8) return tl::unexpected(FrameTextErrc::BadData);
      f.dlc = static_cast<std::uint8_t>(v);
    } else if (!rest.empty()) {
      return tl::unexpected(FrameTextErrc::BadData);
    }
    return f;
  }
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < rest.size() && rest[i] != '_') {
    if (rest[i] == '.') {  // cansend allows '.' separators between bytes
      ++i;
      continue;
    }
    if (i + 1 >= rest.size() || n >= 8) return tl::unexpected(FrameTextErrc::BadData);
    const int hi = hexValue(rest[i]);
    const int lo = hexValue(rest[i + 1]);
    if (hi < 0 || lo < 0) return tl::unexpected(FrameTextErrc::BadData);
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.dlc = static_cast<std::uint8_t>(n);
  if (i < rest.size()) {  // "_X": raw DLC 9..15 for an 8-byte frame (len8_dlc)
    if (rest.size() != i + 2 || n != 8) return tl::unexpected(FrameTextErrc::BadData);
    const int v = hexValue(rest[i + 1]);
    if (v < 9) return tl::unexpected(FrameTextErrc::BadData);
    f.dlc = static_cast<std::uint8_t>(v);
  }
  return f;
}

}  // namespace

std::string_view toString(FrameTextErrc e) {
  switch (e) {
    case FrameTextErrc::Empty: return "empty";
    case FrameTextErrc::BadTimestamp: return "bad_timestamp";
    case FrameTextErrc::BadInterface: return "bad_interface";
    case FrameTextErrc::BadId: return "bad_id";
    case FrameTextErrc::BadData: return "bad_data";
    case FrameTextErrc::CanFdNotSupported: return "canfd_not_supported";
  }
  return "unknown";
}

tl::expected<FrameTextLine, FrameTextErrc> parseFrameText(std::string_view line) {
  std::string_view s = trim(line);
  if (s.empty()) return tl::unexpected(FrameTextErrc::Empty);
  FrameTextLine out;
  if (s.front() == '(') {
    const auto close = s.find(')');
    if (close == std::string_view::npos) return tl::unexpected(FrameTextErrc::BadTimestamp);
    const std::string_view ts = s.substr(1, close - 1);
    const auto dot = ts.find('.');
    if (ts.empty() || dot == std::string_view::npos) return tl::unexpected(FrameTextErrc::BadTimestamp);
    std::uint64_t sec = 0;
    std::uint64_t frac = 0;
    const std::string_view secText = ts.substr(0, dot);
    const std::string_view fracText = ts.substr(dot + 1);
    if (secText.empty() || fracText.empty() || fracText.size() > 9) return tl::unexpected(FrameTextErrc::BadTimestamp);
    auto r1 = std::from_chars(secText.data(), secText.data() + secText.size(), sec);
    auto r2 = std::from_chars(fracText.data(), fracText.data() + fracText.size(), frac);
    if (r1.ec != std::errc{} || r1.ptr != secText.data() + secText.size() || r2.ec != std::errc{} ||
        r2.ptr != fracText.data() + fracText.size()) {
      return tl::unexpected(FrameTextErrc::BadTimestamp);
    }
    double scale = 1.0;
    for (std::size_t k = 0; k < fracText.size(); ++k) scale *= 10.0;
    out.timestamp_s = static_cast<double>(sec) + static_cast<double>(frac) / scale;
    s = trim(s.substr(close + 1));
    const auto sp = s.find_first_of(" \t");
    if (sp == std::string_view::npos || sp == 0) return tl::unexpected(FrameTextErrc::BadInterface);
    out.interface = s.substr(0, sp);
    s = trim(s.substr(sp));
    // candump -L may append " R" / " T" (direction) in some versions: accept a trailing token.
    const auto sp2 = s.find_first_of(" \t");
    if (sp2 != std::string_view::npos) s = s.substr(0, sp2);
  }
  auto f = parseBare(s);
  if (!f) return tl::unexpected(f.error());
  out.frame = *f;
  return out;
}

std::string formatFrameText(const CanFrame& f) {
  char buf[64];
  int n = 0;
  if (f.error) n = std::snprintf(buf, sizeof buf, "%08X#", (f.id & kCanErrMask) | kCanErrFlag);
  else if (f.extended) n = std::snprintf(buf, sizeof buf, "%08X#", f.id & kCanErrMask);
  else n = std::snprintf(buf, sizeof buf, "%03X#", f.id & CanFrame::kMaxStandardId);
  std::string s(buf, static_cast<std::size_t>(n));
  if (f.rtr) {
    s += 'R';
    if (f.dlc > 0 && f.dlc <= 8) s += static_cast<char>('0' + f.dlc);
    return s;
  }
  const std::size_t len = f.dlc > 8 ? 8 : f.dlc;
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < len; ++i) {
    s += kHex[f.data[i] >> 4];
    s += kHex[f.data[i] & 0x0F];
  }
  if (f.dlc > 8) {
    s += '_';
    s += kHex[f.dlc & 0x0F];
  }
  return s;
}

std::string formatCandumpLine(const CanFrame& f, std::int64_t timestamp_ns, std::string_view iface) {
  const auto t = timestamp_ns < 0 ? 0 : timestamp_ns;
  char buf[48];
  const int n = std::snprintf(buf, sizeof buf, "(%010lld.%06lld) ", static_cast<long long>(t / 1'000'000'000),
                              static_cast<long long>((t % 1'000'000'000) / 1000));
  std::string s(buf, static_cast<std::size_t>(n));
  s += iface;
  s += ' ';
  s += formatFrameText(f);
  return s;
}

}  // namespace adcs::protocol
