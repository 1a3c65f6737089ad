#include "adcs/protocol/transport/kernel_frame.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace adcs::protocol::transport {

tl::expected<can_frame, BusError> toKernelFrame(const CanFrame& frame) {
  can_frame raw{};
  if (frame.dlc > 15) {
    return tl::unexpected(BusError{BusErrc::BadFrame, "frame has DLC " + std::to_string(frame.dlc) + " (0..15 allowed)"});
  }
  if (frame.error) {
    raw.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (frame.extended) {
    if (frame.id > CanFrame::kMaxExtendedId) {
      return tl::unexpected(BusError{BusErrc::BadFrame, "extended id beyond 29 bits"});
    }
    raw.can_id = frame.id | CAN_EFF_FLAG;
  } else {
    if (frame.id > CanFrame::kMaxStandardId) {
      return tl::unexpected(BusError{BusErrc::BadFrame, "standard id beyond 11 bits"});
    }
    raw.can_id = frame.id;
  }
  if (frame.rtr && !frame.error) raw.can_id |= CAN_RTR_FLAG;
  raw.len = static_cast<__u8>(std::min<unsigned>(frame.dlc, CAN_MAX_DLEN));
  if (frame.dlc > CAN_MAX_DLEN) raw.len8_dlc = frame.dlc;
  // An RTR frame carries no data bytes on the wire; keep the buffer zeroed.
  if (!frame.rtr || frame.error) std::memcpy(raw.data, frame.data.data(), raw.len);
  return raw;
}

CanFrame fromKernelFrame(const can_frame& raw) {
  CanFrame f;
  f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (raw.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = !f.error && (raw.can_id & CAN_RTR_FLAG) != 0;
  f.id = f.error ? (raw.can_id & CAN_ERR_MASK) : f.extended ? (raw.can_id & CAN_EFF_MASK) : (raw.can_id & CAN_SFF_MASK);
  const unsigned len = std::min<unsigned>(raw.len, CAN_MAX_DLEN);
  f.dlc = static_cast<std::uint8_t>(len);
  if (len == CAN_MAX_DLEN && raw.len8_dlc > CAN_MAX_DLEN && raw.len8_dlc <= CAN_MAX_RAW_DLC) f.dlc = raw.len8_dlc;
  if (!f.rtr) std::memcpy(f.data.data(), raw.data, len);
  return f;
}

}  // namespace adcs::protocol::transport
