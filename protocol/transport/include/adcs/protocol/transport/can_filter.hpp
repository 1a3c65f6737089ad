#pragma once
// Receive filters with SocketCAN CAN_RAW_FILTER semantics, so every transport filters alike:
// a frame passes a filter when (frameIdWithFlags & mask) == (id & mask), where the EFF (29-bit) and RTR
// bits take part in the comparison when matchExtended / matchRtr are set (CAN_EFF_FLAG / CAN_RTR_FLAG in
// can_mask); `invert` negates the match (CAN_INV_FILTER). A frame is received when it passes at least one
// filter. Error frames never pass data filters; they are selected by the error mask (CAN_RAW_ERR_FILTER).
#include <cstdint>
#include <span>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::protocol::transport {

struct CanFilter {
  std::uint32_t id = 0;      // identifier bits (11 or 29), no flag bits
  std::uint32_t mask = 0;    // which identifier bits must match
  bool extended = false;     // required value of the EFF bit (when matchExtended)
  bool rtr = false;          // required value of the RTR bit (when matchRtr)
  bool matchExtended = true;
  bool matchRtr = true;
  bool invert = false;

  // Data frames with exactly this standard (11-bit) identifier.
  static constexpr CanFilter standardId(std::uint32_t id11) { return CanFilter{id11, 0x7FFu, false, false, true, true, false}; }
  // Standard data frames whose identifier matches `id11` under `mask11` (e.g. a function code block).
  static constexpr CanFilter standardMasked(std::uint32_t id11, std::uint32_t mask11) {
    return CanFilter{id11, mask11, false, false, true, true, false};
  }
  // Every frame, standard or extended, data or RTR (the kernel's default filter).
  static constexpr CanFilter all() { return CanFilter{0, 0, false, false, false, false, false}; }

  bool matches(const CanFrame& f) const;
  // The kernel form (struct can_filter fields), for SocketCAN.
  std::uint32_t kernelId() const;
  std::uint32_t kernelMask() const;
};

// CAN_ERR_MASK: every error class. Default of every transport: error frames are subscribed and counted.
inline constexpr std::uint32_t kAllErrorClasses = 0x1FFF'FFFFu;

// True when `f` passes `filters` (data/RTR frames) or `errorMask` (error frames), as the kernel decides.
bool passes(const CanFrame& f, std::span<const CanFilter> filters, std::uint32_t errorMask);

}  // namespace adcs::protocol::transport
