// SocketCanBus bus-off handling without a CAN controller (the CI host kernel has no CAN): the bus is
// adopted on one end of an AF_UNIX SOCK_SEQPACKET pair, the test writes struct can_frame records (what
// a CAN_RAW socket reads) on the other end, and the BusOptions seams stand in for the interface probe
// (sysfs + libsocketcan), can_do_restart() and the clock. The real recvmsg/send paths of the bus run.
// Class bits and data[1] values are those of <linux/can/error.h>.
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/socketcan_bus.hpp"

namespace adcs::protocol::transport {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kMs = 1'000'000;

can_frame dataFrame(canid_t id, std::uint8_t byte) {
  can_frame f{};
  f.can_id = id;
  f.len = 1;
  f.data[0] = byte;
  return f;
}

can_frame errorFrame(canid_t classes, std::uint8_t ctrl = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  return f;
}

// One "interface" seen through the seams: what the probe says, what can_do_restart() answers, a clock.
class TransportBusOff : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv_), 0); }
  void TearDown() override {
    bus_.reset();
    if (sv_[1] >= 0) ::close(sv_[1]);
  }

  BusOptions options() {
    BusOptions o;
    o.log = [this](LogLevel level, std::string_view line) { log_.push_back({level, std::string(line)}); };
    o.controllerProbe = [this](const std::string& iface) {
      probedNames_.push_back(iface);
      return probe_;
    };
    o.restartSyscall = [this](const std::string& iface) {
      restartNames_.push_back(iface);
      if (restartErrno_ != 0) {
        errno = restartErrno_;
        return -1;
      }
      probe_.busOff = false;
      return 0;
    };
    o.monotonicClock = [this] { return now_ns_; };
    return o;
  }
  void open(BusOptions o) { bus_ = SocketCanBus::adopt(sv_[0], "can0", std::move(o)); }
  void open() { open(options()); }

  void peerWrite(const can_frame& f) { ASSERT_EQ(::send(sv_[1], &f, sizeof(f), 0), static_cast<ssize_t>(sizeof(f))); }
  // What the bus sent, if anything.
  std::optional<can_frame> peerRead() {
    can_frame f{};
    const ssize_t n = ::recv(sv_[1], &f, sizeof(f), MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(sizeof(f))) return std::nullopt;
    return f;
  }
  std::optional<CanFrame> next() {
    auto r = bus_->receive(0ns);
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    if (!r || !r->has_value()) return std::nullopt;
    return (*r)->frame;
  }
  CanFrame data(std::uint32_t id, std::uint8_t byte) {
    CanFrame f;
    f.id = id;
    f.dlc = 1;
    f.data[0] = byte;
    return f;
  }
  std::size_t logLinesWith(const std::string& text, std::optional<LogLevel> level = std::nullopt) const {
    std::size_t n = 0;
    for (const auto& [l, line] : log_) {
      if (line.find(text) != std::string::npos && (!level || l == *level)) ++n;
    }
    return n;
  }

  int sv_[2] = {-1, -1};
  std::unique_ptr<SocketCanBus> bus_;
  CanControllerProbe probe_{true, 0, true};  // a real controller, manual restart, bus-off when asked
  int restartErrno_ = 0;
  std::int64_t now_ns_ = 1'000 * kMs;
  std::vector<std::string> probedNames_, restartNames_;
  std::vector<std::pair<LogLevel, std::string>> log_;
};

TEST_F(TransportBusOff, RealControllerBusOffIsCountedReportedAndRestartedOnce) {
  open();
  peerWrite(dataFrame(0x181, 1));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  peerWrite(errorFrame(CAN_ERR_RESTARTED));  // what the kernel's can_restart() reports
  peerWrite(dataFrame(0x182, 2));

  auto f = next();
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, data(0x181, 1));
  EXPECT_TRUE(restartNames_.empty());
  f = next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->error);
  EXPECT_EQ(f->id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));  // still delivered to the process
  EXPECT_EQ(restartNames_, std::vector<std::string>{"can0"});    // restarted at once
  EXPECT_EQ(probedNames_, std::vector<std::string>{"can0"});
  f = next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, static_cast<std::uint32_t>(CAN_ERR_RESTARTED));
  f = next();
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, data(0x182, 2));
  now_ns_ += 10'000 * kMs;
  EXPECT_FALSE(next());
  EXPECT_EQ(restartNames_.size(), 1u);  // exactly one

  const BusCounters c = bus_->counters();
  EXPECT_EQ(c.busOff, 1u);
  EXPECT_EQ(c.restartsRequested, 1u);
  EXPECT_EQ(c.restartsFailed, 0u);
  EXPECT_EQ(c.restartsDeferred, 0u);
  EXPECT_EQ(c.restartsSkipped, 0u);
  EXPECT_EQ(c.restarted, 1u);
  EXPECT_EQ(c.errorFrames, 2u);
  EXPECT_EQ(c.received, 4u);
  EXPECT_EQ(logLinesWith("socketcan:can0: bus-off #1 (CAN_ERR_BUSOFF error frame): restarting the controller",
                         LogLevel::Warning), 1u);
  EXPECT_EQ(logLinesWith("bus-off over: controller restarted by can_do_restart", LogLevel::Info), 1u);
  EXPECT_EQ(log_.size(), 2u);
  // Sending works, and reaches the wire.
  ASSERT_TRUE(bus_->send(data(0x201, 9)));
  auto out = peerRead();
  ASSERT_TRUE(out);
  EXPECT_EQ(out->can_id, 0x201u);
  EXPECT_EQ(out->data[0], 9);
}

TEST_F(TransportBusOff, RepeatedReportWhileStillBusOffIsOneEvent) {
  restartErrno_ = EPERM;  // the restart cannot succeed: the controller stays bus-off
  open();
  for (int i = 0; i < 5; ++i) peerWrite(errorFrame(CAN_ERR_BUSOFF));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(next());
  EXPECT_EQ(bus_->counters().busOff, 1u);
  EXPECT_EQ(bus_->counters().errorFrames, 5u);
  EXPECT_EQ(restartNames_.size(), 1u);
}

TEST_F(TransportBusOff, VirtualInterfaceIsNeverRestarted) {
  probe_ = CanControllerProbe{false, 0, false};  // vcan: no controller
  open();
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  peerWrite(dataFrame(0x181, 3));
  ASSERT_TRUE(next());
  auto f = next();
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, data(0x181, 3));
  EXPECT_TRUE(restartNames_.empty());
  EXPECT_EQ(bus_->counters().busOff, 1u);
  EXPECT_EQ(bus_->counters().restartsSkipped, 1u);
  EXPECT_EQ(bus_->counters().restartsRequested, 0u);
  EXPECT_EQ(logLinesWith("virtual interface: no controller to restart, not restarted", LogLevel::Warning), 1u);
  // No controller is off: sending goes on.
  EXPECT_TRUE(bus_->send(data(0x202, 1)));
  EXPECT_TRUE(peerRead());
  now_ns_ += 10'000 * kMs;
  EXPECT_FALSE(next());
  EXPECT_TRUE(restartNames_.empty());
}

TEST_F(TransportBusOff, KernelAutomaticRestartIsLeftToTheKernel) {
  probe_ = CanControllerProbe{true, 100, true};  // ip link set can0 type can restart-ms 100
  open();
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  EXPECT_TRUE(restartNames_.empty());
  EXPECT_EQ(bus_->counters().restartsSkipped, 1u);
  EXPECT_EQ(logLinesWith("the kernel restarts it after restart-ms 100", LogLevel::Warning), 1u);
  // Bus-off: send refuses with a typed error, nothing reaches the wire.
  auto r = bus_->send(data(0x203, 1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, BusErrc::BusOff);
  EXPECT_EQ(r.error().message, "socketcan:can0: controller is bus-off (the kernel restarts it after restart-ms 100)");
  EXPECT_FALSE(peerRead());
  EXPECT_EQ(bus_->counters().errors, 2u);  // the error frame + the refused send
  // The kernel's restart report ends it.
  peerWrite(errorFrame(CAN_ERR_RESTARTED));
  ASSERT_TRUE(next());
  EXPECT_EQ(bus_->counters().restarted, 1u);
  EXPECT_TRUE(bus_->send(data(0x203, 2)));
  EXPECT_TRUE(peerRead());
  EXPECT_TRUE(restartNames_.empty());
}

TEST_F(TransportBusOff, KernelRestartSeenThroughTheStateWhenTheRestartFrameIsMissed) {
  probe_ = CanControllerProbe{true, 100, true};
  open();
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  now_ns_ += 50 * kMs;
  probe_.busOff = false;  // restarted, but the CAN_ERR_RESTARTED frame was masked out
  EXPECT_EQ(bus_->send(data(0x204, 1)).error().code, BusErrc::BusOff);  // not re-checked before 100 ms
  now_ns_ += 50 * kMs;
  EXPECT_TRUE(bus_->send(data(0x204, 2)));
  EXPECT_EQ(logLinesWith("controller state no longer BUS-OFF", LogLevel::Info), 1u);
  EXPECT_TRUE(restartNames_.empty());
}

TEST_F(TransportBusOff, RestartsAreRateLimited) {
  open();  // default: at most one restart per 100 ms
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  EXPECT_EQ(restartNames_.size(), 1u);
  // Off again 10 ms after the restart: deferred, and sends refused meanwhile.
  now_ns_ += 10 * kMs;
  probe_.busOff = true;
  for (int i = 0; i < 20; ++i) peerWrite(errorFrame(CAN_ERR_BUSOFF));  // a bus that keeps going off
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(next());
  EXPECT_EQ(restartNames_.size(), 1u);
  EXPECT_EQ(bus_->counters().busOff, 2u);
  EXPECT_EQ(bus_->counters().restartsDeferred, 1u);
  auto r = bus_->send(data(0x205, 1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, BusErrc::BusOff);
  EXPECT_NE(r.error().message.find("restart pending (at most one per 100 ms)"), std::string::npos) << r.error().message;
  now_ns_ += 89 * kMs;  // 99 ms after the first restart
  EXPECT_FALSE(next());
  EXPECT_EQ(restartNames_.size(), 1u);
  now_ns_ += 1 * kMs;  // 100 ms: due, made by the next receive()
  EXPECT_FALSE(next());
  EXPECT_EQ(restartNames_.size(), 2u);
  EXPECT_TRUE(bus_->send(data(0x205, 2)));
  EXPECT_EQ(bus_->counters().restartsRequested, 2u);
}

TEST_F(TransportBusOff, DeferredRestartIsMadeWhileReceiveWaits) {
  BusOptions o = options();
  o.monotonicClock = {};  // the real clock: receive() must wake for the due restart by itself
  open(std::move(o));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));  // read microseconds after the first restart: deferred
  ASSERT_TRUE(next());
  probe_.busOff = true;
  ASSERT_TRUE(next());
  ASSERT_EQ(bus_->counters().restartsDeferred, 1u);
  ASSERT_EQ(restartNames_.size(), 1u);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = bus_->receive(400ms);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 400ms);
  EXPECT_EQ(restartNames_.size(), 2u);
  EXPECT_TRUE(bus_->send(data(0x206, 1)));
}

TEST_F(TransportBusOff, RestartFailureIsCountedReportedOnceAndRetriedWithBackoff) {
  restartErrno_ = EPERM;  // an unprivileged process: can_do_restart needs CAP_NET_ADMIN
  open();
  peerWrite(dataFrame(0x181, 1));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  ASSERT_TRUE(next());
  EXPECT_EQ(bus_->counters().restartsRequested, 1u);
  EXPECT_EQ(bus_->counters().restartsFailed, 1u);
  EXPECT_EQ(logLinesWith("can_do_restart failed: Operation not permitted (needs CAP_NET_ADMIN)", LogLevel::Error), 1u);
  auto r = bus_->send(data(0x207, 1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, BusErrc::BusOff);
  EXPECT_NE(r.error().message.find("can_do_restart failed: Operation not permitted"), std::string::npos);
  EXPECT_FALSE(peerRead());
  // Retries at 100, +200, +400 ms ... (doubling, capped at busOffRestartIntervalMax = 5 s).
  std::vector<std::int64_t> callTimes_ms;
  const std::int64_t start = now_ns_;
  for (int step = 0; step < 12'000; ++step) {  // 12 s in 1 ms steps
    now_ns_ += kMs;
    const std::size_t before = restartNames_.size();
    EXPECT_FALSE(next());
    if (restartNames_.size() != before) callTimes_ms.push_back((now_ns_ - start) / kMs);
  }
  EXPECT_EQ(callTimes_ms, (std::vector<std::int64_t>{100, 300, 700, 1500, 3100, 6300, 11300}));
  EXPECT_EQ(bus_->counters().restartsFailed, 8u);
  EXPECT_EQ(logLinesWith("can_do_restart failed", LogLevel::Error), 1u);  // reported once per event
  // Once it works, the bus is back and the frames flow.
  restartErrno_ = 0;
  now_ns_ += 5'000 * kMs;
  EXPECT_FALSE(next());
  EXPECT_EQ(bus_->counters().restartsRequested, 9u);
  EXPECT_EQ(bus_->counters().restartsFailed, 8u);
  EXPECT_TRUE(bus_->send(data(0x207, 2)));
  EXPECT_TRUE(peerRead());
  peerWrite(dataFrame(0x182, 2));
  auto f = next();
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, data(0x182, 2));
}

TEST_F(TransportBusOff, RestartRefusedBecauseNotBusOffMeansRecovered) {
  restartErrno_ = EBUSY;  // the kernel: the controller is not bus-off (it came back by itself)
  open();
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  EXPECT_EQ(bus_->counters().restartsRequested, 1u);
  EXPECT_EQ(bus_->counters().restartsFailed, 0u);
  EXPECT_TRUE(bus_->send(data(0x208, 1)));
}

TEST_F(TransportBusOff, RestartRefusedBecauseRestartMsWasSetLeavesItToTheKernel) {
  restartErrno_ = EINVAL;  // restart-ms configured between the probe and the call
  open();
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  EXPECT_EQ(bus_->counters().restartsFailed, 1u);
  now_ns_ += 10'000 * kMs;
  EXPECT_FALSE(next());  // only the state is re-checked now, no second call
  EXPECT_EQ(restartNames_.size(), 1u);
  EXPECT_EQ(bus_->send(data(0x209, 1)).error().code, BusErrc::BusOff);
  peerWrite(errorFrame(CAN_ERR_RESTARTED));
  ASSERT_TRUE(next());
  EXPECT_TRUE(bus_->send(data(0x209, 2)));
}

TEST_F(TransportBusOff, RestartDisabledByOptionIsReportedAndSendsRefused) {
  BusOptions o = options();
  o.restartOnBusOff = false;
  open(std::move(o));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(next());
  EXPECT_TRUE(restartNames_.empty());
  EXPECT_EQ(bus_->counters().restartsSkipped, 1u);
  EXPECT_EQ(logLinesWith("restart on bus-off disabled; restart it with: ip link set can0 type can restart", LogLevel::Error), 1u);
  EXPECT_EQ(bus_->send(data(0x20A, 1)).error().code, BusErrc::BusOff);
  // A controller that recovers on its own reports error-active again.
  peerWrite(errorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  ASSERT_TRUE(next());
  EXPECT_TRUE(bus_->send(data(0x20A, 2)));
  EXPECT_TRUE(restartNames_.empty());
}

TEST_F(TransportBusOff, HandledAlsoWhenErrorFramesAreNotDelivered) {
  BusOptions o = options();
  o.deliverErrorFrames = false;
  open(std::move(o));
  peerWrite(dataFrame(0x181, 1));
  peerWrite(errorFrame(CAN_ERR_BUSOFF));
  peerWrite(errorFrame(CAN_ERR_RESTARTED));
  peerWrite(dataFrame(0x182, 2));
  // receive(0) may come back empty after an undelivered error frame; a timeout reads on.
  auto r = bus_->receive(1s);
  ASSERT_TRUE(r && r->has_value());
  EXPECT_EQ((*r)->frame, data(0x181, 1));
  r = bus_->receive(1s);
  ASSERT_TRUE(r && r->has_value());
  EXPECT_EQ((*r)->frame, data(0x182, 2));
  const BusCounters c = bus_->counters();
  EXPECT_EQ(c.busOff, 1u);
  EXPECT_EQ(c.restartsRequested, 1u);
  EXPECT_EQ(c.restarted, 1u);
  EXPECT_EQ(c.received, 2u);
}

TEST(TransportBusErrc, BusOffHasAName) { EXPECT_EQ(toString(BusErrc::BusOff), "controller bus-off"); }

}  // namespace
}  // namespace adcs::protocol::transport
