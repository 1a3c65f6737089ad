#pragma once
// The one frame type every part of adcs-hil exchanges: the codec encodes into it and decodes from it,
// the transports (SocketCAN, in-memory, UDP loopback) carry it, the candump log reads and writes it.
// Deliberately independent of <linux/can.h> so the codec stays standard-library only; the SocketCAN
// transport converts to and from `struct can_frame` at the socket boundary.
#include <array>
#include <cstdint>

namespace adcs::protocol {

struct CanFrame {
  static constexpr std::uint32_t kMaxStandardId = 0x7FFu;
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFF'FFFFu;

  std::uint32_t id = 0;         // identifier without flag bits (11-bit or 29-bit)
  bool extended = false;        // 29-bit identifier (CAN 2.0B); never valid in this ICD
  bool rtr = false;             // remote transmission request; never valid in this ICD
  bool error = false;           // error frame (id carries the CAN_ERR_* class bits as SocketCAN does)
  std::uint8_t dlc = 0;         // data length code as received, 0..15 (classic CAN carries at most 8 bytes)
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

}  // namespace adcs::protocol
