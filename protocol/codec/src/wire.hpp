#pragma once
// Internal little-endian and scaling helpers of the codec (not installed, not public).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace adcs::protocol::wire {

using Bytes8 = std::array<std::uint8_t, 8>;

inline void putU16(Bytes8& b, int at, std::uint16_t v) {
  b[static_cast<std::size_t>(at)] = static_cast<std::uint8_t>(v & 0xFFu);
  b[static_cast<std::size_t>(at) + 1] = static_cast<std::uint8_t>(v >> 8);
}
inline void putI16(Bytes8& b, int at, std::int16_t v) { putU16(b, at, static_cast<std::uint16_t>(v)); }
inline void putU32(Bytes8& b, int at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    b[static_cast<std::size_t>(at + i)] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
  }
}
inline void putI32(Bytes8& b, int at, std::int32_t v) { putU32(b, at, static_cast<std::uint32_t>(v)); }
inline void putI24(Bytes8& b, int at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 3; ++i) {
    b[static_cast<std::size_t>(at + i)] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFFu);
  }
}

inline std::uint16_t getU16(const Bytes8& b, int at) {
  return static_cast<std::uint16_t>(b[static_cast<std::size_t>(at)] |
                                    (b[static_cast<std::size_t>(at) + 1] << 8));
}
inline std::int16_t getI16(const Bytes8& b, int at) { return static_cast<std::int16_t>(getU16(b, at)); }
inline std::uint32_t getU32(const Bytes8& b, int at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    v |= static_cast<std::uint32_t>(b[static_cast<std::size_t>(at + i)]) << (8 * i);
  }
  return v;
}
inline std::int32_t getI32(const Bytes8& b, int at) { return static_cast<std::int32_t>(getU32(b, at)); }
inline std::int32_t getI24(const Bytes8& b, int at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 3; ++i) {
    v |= static_cast<std::uint32_t>(b[static_cast<std::size_t>(at + i)]) << (8 * i);
  }
  if ((v & 0x80'0000u) != 0) v |= 0xFF00'0000u;  // sign-extend
  return static_cast<std::int32_t>(v);
}

// Round-to-nearest quantisation with saturation to [minRaw, maxRaw]; NaN -> 0 (clamped into range).
inline std::int64_t quantize(double value, double lsb, std::int64_t minRaw, std::int64_t maxRaw) {
  if (std::isnan(value)) return std::clamp<std::int64_t>(0, minRaw, maxRaw);
  const double r = std::round(value / lsb);
  if (r <= static_cast<double>(minRaw)) return minRaw;
  if (r >= static_cast<double>(maxRaw)) return maxRaw;
  return static_cast<std::int64_t>(r);
}
inline std::int16_t quantizeI16(double value, double lsb, std::int16_t minRaw = -32767,
                                std::int16_t maxRaw = 32767) {
  return static_cast<std::int16_t>(quantize(value, lsb, minRaw, maxRaw));
}

}  // namespace adcs::protocol::wire
