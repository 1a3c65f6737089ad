#pragma once
// UDP loopback fallback for hosts without CAN (docs/transports.md). `udp:PORT` is one bus made of the
// 16 ports PORT..PORT+15 on 127.0.0.1 only: each node binds the first free one, takes every other port
// of the range that is in use as a peer (a bind probe), announces itself to them (HELLO, answered by
// HELLO-ACK), and sends every frame as one datagram to each known peer; BYE on close. No hub process, no multicast, no other address: datagrams from anywhere but 127.0.0.1 and the
// bus's ports are ignored. Each datagram carries a struct can_frame (16 bytes) behind an 8-byte header.
// Receive timestamps are the kernel's (SO_TIMESTAMPNS, CLOCK_REALTIME). Opening one logs a warning
// through BusOptions::log (the fallback is always announced).
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdint>
#include <memory>
#include <deque>
#include <vector>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {

inline constexpr std::uint16_t kUdpDefaultPort = 47400;  // `auto` uses udp:47400 when there is no vcan0
inline constexpr int kUdpBusSlots = 16;                   // ports per bus: nodes per bus

class UdpBus final : public Bus {
 public:
  static tl::expected<std::unique_ptr<UdpBus>, BusError> open(std::uint16_t basePort, BusOptions options = {});
  ~UdpBus() override;

  tl::expected<void, BusError> send(const CanFrame& frame) override;
  tl::expected<std::size_t, BusError> sendBatch(std::span<const CanFrame> frames) override;
  tl::expected<std::optional<ReceivedFrame>, BusError> receive(std::chrono::nanoseconds timeout) override;
  tl::expected<void, BusError> setFilters(std::span<const CanFilter> filters, std::uint32_t errorMask) override;
  BusCounters counters() const override { return counters_; }
  int pollFd() const override { return fd_; }
  std::string uri() const override { return "udp:" + std::to_string(basePort_); }

  std::uint16_t boundPort() const { return port_; }
  std::size_t peerCount() const { return peers_.size(); }

 private:
  UdpBus(int fd, std::uint16_t basePort, std::uint16_t port, BusOptions options);
  static constexpr int kRxBatch = 32;
  struct RxBatch;  // recvmmsg buffers
  tl::expected<int, BusError> readBatch();
  void handleDatagram(const std::uint8_t* buf, std::size_t n, const sockaddr_in& from, msghdr& msg);
  void sendControl(std::uint8_t type, std::uint16_t toPort);
  void drainControl();

  int fd_ = -1;
  std::uint16_t basePort_ = 0;
  std::uint16_t port_ = 0;
  BusOptions options_;
  BusCounters counters_;
  std::vector<std::uint16_t> peers_;
  std::vector<CanFilter> filters_{CanFilter::all()};
  std::uint32_t errorMask_ = kAllErrorClasses;
  std::deque<ReceivedFrame> pending_;  // frames read while looking for control datagrams in send()
  std::int64_t nextDrain_ns_ = 0;
  std::uint32_t lastOverflow_ = 0;
  std::unique_ptr<RxBatch> rx_;
};

}  // namespace adcs::protocol::transport
