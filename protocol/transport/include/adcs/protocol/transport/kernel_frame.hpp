#pragma once
// The project frame <-> the kernel's struct can_frame (<linux/can.h>): CAN_EFF_FLAG, CAN_RTR_FLAG and
// CAN_ERR_FLAG in can_id, len (0..8) plus len8_dlc for a DLC of 9..15. Used by the SocketCAN transport
// and as the UDP fallback's payload.
#include <linux/can.h>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/transport/bus_error.hpp"

namespace adcs::protocol::transport {

// Fails with BadFrame for an id beyond 11 bits (standard) / 29 bits (extended) or dlc > 15.
tl::expected<can_frame, BusError> toKernelFrame(const CanFrame& frame);
CanFrame fromKernelFrame(const can_frame& raw);

}  // namespace adcs::protocol::transport
