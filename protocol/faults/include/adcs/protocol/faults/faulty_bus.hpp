#pragma once
// The fault-injecting bus decorator (issue 8; docs/reliability.md): wraps any transport Bus and applies
// a FaultPlan to what the wrapped node sends and/or receives. It is itself a Bus, so a process or a test
// swaps it in without changing anything else.
//
//  - Time: rule windows use the plan's time base (bus time from the SYNC frames the decorator sees
//    before any fault, so a window is the same simulated interval in lock-step, scaled and real time;
//    or the clock). Delays, reorder hold-off and the babble rate use the clock (default: steady clock
//    since construction; tests and lock-step drivers pass their own).
//  - Held frames (delay, reorder) are released by later send()/receive() calls; receive(timeout) waits
//    no longer than the next release.
//  - Every injected fault is counted per kind and recorded as a FaultEvent (time, bus time, kind,
//    direction, frame); the event list is bounded (maxEvents, further events counted only) and is
//    written as CSV or JSON lines (writeEventLog). Babble floods are recorded as start/stop events
//    and counted per frame.
//  - Single-threaded like every Bus: send and receive from one thread at a time.
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/protocol/faults/fault_plan.hpp"
#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::faults {

struct FaultEvent {
  std::int64_t clock_ns = 0;  // the decorator's clock
  double busTime_s = 0.0;     // the plan's time base
  FaultKind kind = FaultKind::Drop;
  Direction direction = Direction::Send;  // Send or Receive
  std::size_t rule = 0;       // index into the plan
  CanFrame frame{};           // the frame affected (as it was before the fault), or the injected one
  std::string detail;         // e.g. "delay 23.1 ms", "dlc 8->3", "bit 17", "babble start"
};

struct FaultCounters {
  std::uint64_t matched = 0;                       // frames some rule matched (inside its window)
  std::uint64_t perKind[kFaultKindCount] = {};     // injected faults by FaultKind (babble: frames sent)
  std::uint64_t eventsNotRecorded = 0;             // beyond maxEvents
  std::uint64_t held = 0;                          // frames held now (delay/reorder)
  std::uint64_t syncSeen = 0;                      // SYNC frames seen (time base)
  std::uint64_t babbleOverflow = 0;                // receive-side flood frames beyond the bounded queue
  std::uint64_t of(FaultKind k) const { return perKind[static_cast<std::size_t>(k)]; }
};

struct FaultyBusOptions {
  std::function<std::int64_t()> clock_ns{};  // empty: steady clock since construction
  std::size_t maxEvents = 1'000'000;
  std::size_t maxBabblePerCall = 4096;       // bounds the work one call does catching up a flood
  std::string name;                          // in uri(): "faults(<name>)+<inner uri>"
  // The event log (empty: not written). Streamed: the header at construction, each event as it is
  // recorded, flushed at least every eventLogFlushPeriod_ns of the steady clock and when the decorator
  // is destroyed, so a process killed mid-run (SIGKILL) leaves all but its last ~100 ms of events.
  std::filesystem::path eventLog;
  std::int64_t eventLogFlushPeriod_ns = 100'000'000;
};

class FaultyBus final : public transport::Bus {
 public:
  FaultyBus(std::unique_ptr<transport::Bus> inner, FaultPlan plan, FaultyBusOptions options = {});
  ~FaultyBus() override;

  tl::expected<void, transport::BusError> send(const CanFrame& frame) override;
  tl::expected<std::optional<transport::ReceivedFrame>, transport::BusError> receive(std::chrono::nanoseconds timeout) override;
  tl::expected<void, transport::BusError> setFilters(std::span<const transport::CanFilter> filters,
                                                     std::uint32_t errorMask = transport::kAllErrorClasses) override;
  // The inner bus's counters (what really crossed the transport).
  transport::BusCounters counters() const override;
  int pollFd() const override;
  std::string uri() const override;

  // Releases due held frames and emits due babble frames without waiting (for loops that only send).
  void service();

  const FaultPlan& plan() const { return plan_; }
  FaultCounters faultCounters() const;
  const std::vector<FaultEvent>& events() const { return events_; }
  double busTime_s() const;
  transport::Bus& inner() { return *inner_; }

  // CSV (header t_clock_s,t_bus_s,kind,direction,rule,id,dlc,data,detail) or, for a .json/.jsonl path,
  // one JSON object per line. Returns an error line when the file cannot be written.
  tl::expected<void, std::string> writeEventLog(const std::filesystem::path& path) const;

 private:
  struct RuleState;
  struct Held {
    std::int64_t due_ns;
    std::uint64_t order;
    CanFrame frame;
    std::int64_t timestamp_ns;
    bool reorder;  // released after the next frame in its direction (or at due_ns at the latest)
  };
  std::int64_t now() const;
  bool active(std::size_t rule) const;
  // Applies the rules of `dir` to f; appends the frames to pass on (now) to `out`, holds others.
  void apply(Direction dir, const CanFrame& f, std::int64_t timestamp_ns, std::vector<transport::ReceivedFrame>& out);
  void record(FaultKind kind, Direction dir, std::size_t rule, const CanFrame& f, std::string detail);
  void appendEvent(FaultEvent e);  // bounded by maxEvents; streamed to the event log when it is open
  void observeSync(const CanFrame& f);
  tl::expected<void, transport::BusError> flushSend();
  tl::expected<void, transport::BusError> emitBabble();
  void releaseDue(std::deque<Held>& q, std::vector<transport::ReceivedFrame>& out, bool afterFrame);

  std::unique_ptr<transport::Bus> inner_;
  FaultPlan plan_;
  FaultyBusOptions options_;
  std::int64_t start_ns_ = 0;
  std::vector<RuleState> state_;
  std::deque<Held> heldSend_;
  std::deque<Held> heldReceive_;
  std::deque<transport::ReceivedFrame> readyReceive_;
  std::vector<transport::CanFilter> filters_{transport::CanFilter::all()};
  std::uint32_t errorMask_ = transport::kAllErrorClasses;
  std::uint64_t order_ = 0;
  FaultCounters counters_{};
  std::vector<FaultEvent> events_;
  std::unique_ptr<std::ofstream> eventStream_;  // the streamed event log (null: not open)
  bool eventStreamJson_ = false;
  std::int64_t eventStreamFlushed_ns_ = 0;
};

// One-call entry point for the processes: returns `bus` unchanged when the plan is empty, else wrapped.
std::unique_ptr<transport::Bus> wrapWithFaults(std::unique_ptr<transport::Bus> bus, FaultPlan plan,
                                               FaultyBusOptions options = {});

// Everything a process needs in one call: the scenario's table (may be null), the --fault specs, the
// wrapped bus. Errors name the bad key ("<file>: bus_faults.rule[1]: kind: ...").
tl::expected<std::unique_ptr<transport::Bus>, FaultConfigError> applyFaults(std::unique_ptr<transport::Bus> bus,
                                                                            const toml::table* scenarioFaults,
                                                                            const std::vector<std::string>& specs,
                                                                            FaultyBusOptions options = {});

}  // namespace adcs::protocol::faults
