#pragma once
// Bus URIs, the same in every program (docs/transports.md):
//   socketcan:IFACE   SocketCAN on IFACE (vcan0, can0, ...)
//   udp:PORT | udp    UDP loopback fallback on 127.0.0.1:PORT..PORT+15 (default port 47400)
//   mem:NAME | mem:   in-memory bus NAME of this process (tests)
//   auto              socketcan:vcan0 when vcan0 exists and the kernel has CAN, else udp:47400 with a warning
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {

struct SocketCanUri { std::string interface; };
struct UdpUri { std::uint16_t port; };
struct MemUri { std::string name; };
struct AutoUri {};
using BusUri = std::variant<SocketCanUri, UdpUri, MemUri, AutoUri>;

tl::expected<BusUri, BusError> parseBusUri(std::string_view uri);
std::string toString(const BusUri& uri);

// Opens the bus `uri` names. `auto` logs which bus it chose (a warning when it is the fallback).
tl::expected<std::unique_ptr<Bus>, BusError> openBus(std::string_view uri, BusOptions options = {});

// What `auto` resolves to on this host right now.
BusUri resolveAuto();

}  // namespace adcs::protocol::transport
