#pragma once
// Text forms of a CanFrame: can-utils "ID#HEX" (cansend syntax) and candump -L log lines
// "(1700000000.123456) vcan0 191#0102030405060708". Classic CAN only (CAN FD "##" is rejected).
// ID with 3 hex digits = standard, 8 digits = extended (bit 29 = CAN_ERR_FLAG marks an error frame,
// as candump prints it); "R" or "R<dlc>" after '#' = RTR; "_<dlc hex>" suffix = DLC 9..15 (len8_dlc).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::protocol {

enum class FrameTextErrc : std::uint8_t { Empty, BadTimestamp, BadInterface, BadId, BadData, CanFdNotSupported };
std::string_view toString(FrameTextErrc e);

struct FrameTextLine {
  std::optional<double> timestamp_s;  // candump -L "(sec.usec)"
  std::string_view interface;         // "vcan0"; empty for a bare ID#HEX
  CanFrame frame;
};

// Accepts "ID#HEX" or "(ts) iface ID#HEX"; leading/trailing blanks ignored.
tl::expected<FrameTextLine, FrameTextErrc> parseFrameText(std::string_view line);
// "191#0102..." in candump -L spelling (3 or 8 hex digit ID, uppercase hex, R for RTR, _X for dlc > 8).
std::string formatFrameText(const CanFrame& f);
// candump -L line: "(%010llu.%06llu) iface ID#HEX".
std::string formatCandumpLine(const CanFrame& f, std::int64_t timestamp_ns, std::string_view iface);

}  // namespace adcs::protocol
