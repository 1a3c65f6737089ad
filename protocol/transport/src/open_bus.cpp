#include "adcs/protocol/transport/open_bus.hpp"

#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <charconv>

#include "adcs/protocol/transport/mem_bus.hpp"
#include "adcs/protocol/transport/socketcan_bus.hpp"
#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::protocol::transport {

namespace {

tl::unexpected<BusError> badUri(std::string_view uri, const std::string& why) {
  return tl::unexpected(BusError{BusErrc::BadUri, "bus URI '" + std::string(uri) + "': " + why +
                                                      " (expected socketcan:IFACE, udp:PORT, udp, mem:NAME or auto)"});
}

bool validInterfaceName(std::string_view name) {
  if (name.empty() || name.size() >= IFNAMSIZ) return false;
  for (const char c : name) {
    if (c == '/' || c == ':' || c <= ' ' || c > '~') return false;
  }
  return true;
}

}  // namespace

tl::expected<BusUri, BusError> parseBusUri(std::string_view uri) {
  if (uri == "auto") return BusUri{AutoUri{}};
  if (uri == "udp") return BusUri{UdpUri{kUdpDefaultPort}};
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) return badUri(uri, "no scheme");
  const std::string_view scheme = uri.substr(0, colon);
  const std::string_view rest = uri.substr(colon + 1);
  if (scheme == "socketcan") {
    if (!validInterfaceName(rest)) {
      return badUri(uri, "interface name must be 1..15 printable characters without '/', ':' or blanks");
    }
    return BusUri{SocketCanUri{std::string(rest)}};
  }
  if (scheme == "udp") {
    unsigned value = 0;
    const auto* first = rest.data();
    const auto* last = rest.data() + rest.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (rest.empty() || ec != std::errc{} || ptr != last) return badUri(uri, "port is not a decimal number");
    if (value == 0 || value > 65535u - (kUdpBusSlots - 1)) {
      return badUri(uri, "port must be 1.." + std::to_string(65535 - (kUdpBusSlots - 1)));
    }
    return BusUri{UdpUri{static_cast<std::uint16_t>(value)}};
  }
  if (scheme == "mem") {
    if (rest.find('/') != std::string_view::npos) return badUri(uri, "a mem bus name has no '/'");
    return BusUri{MemUri{std::string(rest)}};
  }
  return badUri(uri, "unknown scheme '" + std::string(scheme) + "'");
}

std::string toString(const BusUri& uri) {
  struct Visitor {
    std::string operator()(const SocketCanUri& u) const { return "socketcan:" + u.interface; }
    std::string operator()(const UdpUri& u) const { return "udp:" + std::to_string(u.port); }
    std::string operator()(const MemUri& u) const { return "mem:" + u.name; }
    std::string operator()(const AutoUri&) const { return "auto"; }
  };
  return std::visit(Visitor{}, uri);
}

BusUri resolveAuto() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, 1 /* CAN_RAW */);
  if (fd >= 0) {
    ::close(fd);
    if (if_nametoindex("vcan0") != 0) return SocketCanUri{"vcan0"};
  }
  return UdpUri{kUdpDefaultPort};
}

tl::expected<std::unique_ptr<Bus>, BusError> openBus(std::string_view uri, BusOptions options) {
  auto parsed = parseBusUri(uri);
  if (!parsed) return tl::unexpected(parsed.error());
  BusUri target = *parsed;
  if (std::holds_alternative<AutoUri>(target)) {
    target = resolveAuto();
    if (options.log) {
      if (std::holds_alternative<UdpUri>(target)) {
        options.log(LogLevel::Warning, "bus 'auto': no usable vcan0 (kernel without CAN or no interface), using the "
                                       "fallback " + toString(target));
      } else {
        options.log(LogLevel::Info, "bus 'auto': using " + toString(target));
      }
    }
  }
  if (const auto* s = std::get_if<SocketCanUri>(&target)) {
    auto bus = SocketCanBus::open(s->interface, std::move(options));
    if (!bus) return tl::unexpected(bus.error());
    return std::unique_ptr<Bus>(std::move(*bus));
  }
  if (const auto* u = std::get_if<UdpUri>(&target)) {
    auto bus = UdpBus::open(u->port, std::move(options));
    if (!bus) return tl::unexpected(bus.error());
    return std::unique_ptr<Bus>(std::move(*bus));
  }
  const auto& m = std::get<MemUri>(target);
  static std::atomic<std::uint64_t> node{0};
  return MemBusHub::named(m.name)->attach("node" + std::to_string(++node), std::move(options));
}

}  // namespace adcs::protocol::transport
