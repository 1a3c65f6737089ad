#pragma once
// Shared input decoding for the protocol fuzzers: 13-byte records -> CanFrame.
//   bytes 0..3: identifier, little-endian; bit 31 = extended, bit 30 = RTR, bit 29 = error frame
//   byte 4:     DLC (low 4 bits, 0..15)
//   bytes 5..12: data
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::protocol::fuzz {

inline constexpr std::size_t kRecord = 13;

inline CanFrame frameFrom(const std::uint8_t* p, std::size_t n) {
  std::uint8_t r[kRecord] = {};
  for (std::size_t i = 0; i < n && i < kRecord; ++i) r[i] = p[i];
  const std::uint32_t word = static_cast<std::uint32_t>(r[0]) | (static_cast<std::uint32_t>(r[1]) << 8) |
                             (static_cast<std::uint32_t>(r[2]) << 16) | (static_cast<std::uint32_t>(r[3]) << 24);
  CanFrame f;
  f.extended = (word & 0x8000'0000u) != 0;
  f.rtr = (word & 0x4000'0000u) != 0;
  f.error = (word & 0x2000'0000u) != 0;
  f.id = f.extended || f.error ? (word & CanFrame::kMaxExtendedId) : (word & 0x0FFFu);  // 0x800..0xFFF: invalid std ids
  f.dlc = static_cast<std::uint8_t>(r[4] & 0x0F);
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = r[5 + i];
  return f;
}

// A violated invariant is a finding: abort so libFuzzer records the input.
#define ADCS_FUZZ_CHECK(cond) \
  do {                        \
    if (!(cond)) std::abort(); \
  } while (0)

}  // namespace adcs::protocol::fuzz
