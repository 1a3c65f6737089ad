#pragma once
// SocketCAN transport, the main path (docs/transports.md): a raw CAN socket (CAN_RAW) bound to one
// interface; kernel filters (CAN_RAW_FILTER with CAN_EFF_FLAG/CAN_RTR_FLAG in the masks), error frames
// subscribed (CAN_RAW_ERR_FILTER) and counted, kernel receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME)
// and the kernel's receive-overflow counter (SO_RXQ_OVFL) read with recvmsg; ENOBUFS/EAGAIN on send
// retried with bounded back-off. Link facts come from libsocketcan where the interface has them.
// Bus-off (CAN_ERR_BUSOFF error frames) is counted, reported once per event through BusOptions::log and
// answered by a rate-limited can_do_restart() on a real controller without kernel restart-ms; meanwhile
// send() fails with BusErrc::BusOff (docs/transports.md "Bus-off").
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {

// What libsocketcan can tell about the link. Virtual interfaces (vcan) have no bit timing or controller
// state: those fields stay empty and `notes` says so; that is not an error.
struct LinkInfo {
  std::string interface;
  std::optional<std::uint32_t> bitrate_bps;
  std::optional<std::string> state;  // "ERROR-ACTIVE", "ERROR-WARNING", "ERROR-PASSIVE", "BUS-OFF", ...
  std::optional<std::uint16_t> txErrorCounter, rxErrorCounter;
  std::optional<std::uint64_t> rxPackets, txPackets, rxDropped, txDropped, rxErrors, txErrors;
  std::vector<std::string> notes;  // e.g. "bitrate: not reported by vcan0 (virtual CAN has no bit timing)"
};

class SocketCanBus final : public Bus {
 public:
  // Opens and binds a raw CAN socket on `interface`. Fails with one clear line: NoCanSupport
  // (EAFNOSUPPORT: kernel without CAN, e.g. this project's CI host; use scripts/vcan-run.sh or udp:),
  // NoSuchInterface, InterfaceDown, PermissionDenied, SocketError.
  static tl::expected<std::unique_ptr<SocketCanBus>, BusError> open(const std::string& interface,
                                                                     BusOptions options = {});
  // Wraps a socket the caller has already opened and bound (ownership passes to the bus), named
  // `interface` for URIs, logs and the bus-off probe. Nothing is configured on it: the SO_TIMESTAMPNS/
  // SO_RXQ_OVFL/error-filter set-up of open() is the caller's. The unit tests pass one end of an
  // AF_UNIX SOCK_SEQPACKET pair carrying struct can_frame records (the CI host kernel has no CAN).
  static std::unique_ptr<SocketCanBus> adopt(int fd, std::string interface, BusOptions options = {});
  ~SocketCanBus() override;

  tl::expected<void, BusError> send(const CanFrame& frame) override;
  tl::expected<std::optional<ReceivedFrame>, BusError> receive(std::chrono::nanoseconds timeout) override;
  tl::expected<void, BusError> setFilters(std::span<const CanFilter> filters, std::uint32_t errorMask) override;
  BusCounters counters() const override { return counters_; }
  int pollFd() const override { return fd_; }
  std::string uri() const override { return "socketcan:" + interface_; }

  // libsocketcan link state/statistics (never fails: missing facts are reported in notes).
  LinkInfo linkInfo() const;
  const std::string& interface() const { return interface_; }

 private:
  SocketCanBus(int fd, std::string interface, BusOptions options);
  tl::expected<std::optional<ReceivedFrame>, BusError> readOne();

  // Bus-off handling (socketcan_bus.cpp): error-frame classes in, restarts out.
  std::int64_t nowNs() const;
  CanControllerProbe probeController() const;
  void onErrorFrame(const CanFrame& frame);
  void enterBusOff();
  void leaveBusOff(const std::string& why);
  void attemptRestart();
  void serviceBusOff();  // a due restart; a state re-check while the kernel or someone else restarts
  std::int64_t nsUntilBusOffWork() const;  // for receive(): wake for the next due action (-1: none)

  struct BusOffState {
    bool active = false;     // the controller is bus-off as far as we know: send() refuses
    bool ours = false;       // we restart it (real controller, restart-ms 0, restartOnBusOff)
    bool pending = false;    // a restart (ours) or a state re-check (not ours) is due at due_ns
    std::int64_t due_ns = 0;
    std::int64_t lastRestart_ns = 0;
    bool restartedOnce = false;   // lastRestart_ns is valid
    int failures = 0;             // consecutive failed restarts in this event
    std::string status;           // why send() refuses, for its message
  };

  int fd_ = -1;
  std::string interface_;
  BusOptions options_;
  BusCounters counters_;
  std::uint32_t lastOverflow_ = 0;  // SO_RXQ_OVFL is cumulative per socket
  BusOffState busOff_;
};

}  // namespace adcs::protocol::transport
