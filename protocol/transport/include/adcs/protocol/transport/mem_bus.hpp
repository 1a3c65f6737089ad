#pragma once
// In-memory CAN bus for tests (docs/transports.md): any number of nodes on one hub, each with its own
// filters, counters and bounded receive queue; a frame sent by one node reaches every other node (not
// the sender, as SocketCAN with CAN_RAW_RECV_OWN_MSGS off). Thread-safe across nodes. Fault hooks
// (drop, delay, duplicate, reorder, corrupt) act per delivery, from a seeded generator, so a test that
// sets probability 1 (or a fixed seed) is deterministic.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {

struct MemFaults {
  double dropProbability = 0.0;       // delivery silently lost (the receiver's `dropped` does not see it)
  double duplicateProbability = 0.0;  // delivered twice
  double reorderProbability = 0.0;    // held back and delivered after the next frame to that node
  double corruptProbability = 0.0;    // one data bit flipped (an id bit when dlc == 0)
  std::chrono::nanoseconds delay{0};  // every delivery becomes visible this long after send
  std::uint64_t seed = 1;
  // Which deliveries the faults apply to (sender name, receiver name, frame); empty: all.
  std::function<bool(std::string_view from, std::string_view to, const CanFrame&)> applies{};
};

class MemBusHub : public std::enable_shared_from_this<MemBusHub> {
 public:
  static std::shared_ptr<MemBusHub> create(std::size_t queueCapacity = 4096);
  // The process-wide hub for `mem:NAME` URIs (created on first use).
  static std::shared_ptr<MemBusHub> named(const std::string& name);

  // A new node on this bus. `name` appears in uri() ("mem:<hub>/<name>") and in fault hooks.
  std::unique_ptr<Bus> attach(std::string name, BusOptions options = {});
  void setFaults(MemFaults faults);
  void clearFaults() { setFaults(MemFaults{}); }
  // Test clock for timestamps and delays (CLOCK_REALTIME ns); default reads the real clock.
  void setClock(std::function<std::int64_t()> realtimeNs);

  struct Impl;
  explicit MemBusHub(std::size_t queueCapacity);
  ~MemBusHub();

 private:
  std::unique_ptr<Impl> impl_;
  friend class MemBusNode;
};

}  // namespace adcs::protocol::transport
