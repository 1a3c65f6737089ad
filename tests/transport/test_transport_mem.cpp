// In-memory bus: delivery semantics (every other node, not the sender), filters, counters, bounded
// queues, pollable fd, and each fault hook (drop, delay, duplicate, reorder, corrupt).
#include <poll.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/asio_wait.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"

namespace adcs::protocol::transport {
namespace {

using namespace std::chrono_literals;

CanFrame frame(std::uint32_t id, std::uint8_t b0 = 0) {
  CanFrame f;
  f.id = id;
  f.dlc = 2;
  f.data = {b0, 0x5A};
  return f;
}

std::optional<ReceivedFrame> recv(Bus& b, std::chrono::nanoseconds t = 0ns) {
  auto r = b.receive(t);
  EXPECT_TRUE(r);
  return r ? *r : std::nullopt;
}

TEST(TransportMem, DeliversToEveryOtherNodeNotTheSender) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b"), c = hub->attach("c");
  ASSERT_TRUE(a->send(frame(0x181, 7)));
  auto rb = recv(*b), rc = recv(*c);
  ASSERT_TRUE(rb && rc);
  EXPECT_EQ(rb->frame, frame(0x181, 7));
  EXPECT_EQ(rc->frame, frame(0x181, 7));
  EXPECT_FALSE(recv(*a));
  EXPECT_EQ(a->counters().sent, 1u);
  EXPECT_EQ(b->counters().received, 1u);
  EXPECT_EQ(a->counters().received, 0u);
  EXPECT_EQ(a->uri(), "mem:bus/a");
}

TEST(TransportMem, TimestampsComeFromTheHubClock) {
  auto hub = MemBusHub::create();
  hub->setClock([] { return std::int64_t{1'700'000'000'123'456'000}; });
  auto a = hub->attach("a"), b = hub->attach("b");
  ASSERT_TRUE(a->send(frame(0x80)));
  EXPECT_EQ(recv(*b)->timestamp_ns, 1'700'000'000'123'456'000);
}

TEST(TransportMem, FiltersAndErrorMaskApplyPerNode) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  const CanFilter only181[] = {CanFilter::standardId(0x181)};
  ASSERT_TRUE(b->setFilters(only181, 0));
  ASSERT_TRUE(a->send(frame(0x182)));
  ASSERT_TRUE(a->send(frame(0x181)));
  CanFrame err;
  err.error = true;
  err.id = 0x4;
  err.dlc = 8;
  ASSERT_TRUE(a->send(err));
  auto got = recv(*b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame.id, 0x181u);
  EXPECT_FALSE(recv(*b));  // 0x182 filtered, the error frame masked out
  ASSERT_TRUE(b->setFilters(only181, kAllErrorClasses));
  ASSERT_TRUE(a->send(err));
  got = recv(*b);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->frame.error);
  EXPECT_EQ(b->counters().errorFrames, 1u);
  EXPECT_EQ(b->counters().errors, 1u);
}

TEST(TransportMem, ErrorFramesCountedEvenWhenNotDelivered) {
  auto hub = MemBusHub::create();
  BusOptions quiet;
  quiet.deliverErrorFrames = false;
  auto a = hub->attach("a"), b = hub->attach("b", quiet);
  CanFrame err;
  err.error = true;
  err.id = 0x40;  // CAN_ERR_BUSOFF
  err.dlc = 8;
  ASSERT_TRUE(a->send(err));
  ASSERT_TRUE(a->send(frame(0x10)));
  auto got = recv(*b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame.id, 0x10u);
  EXPECT_EQ(b->counters().errorFrames, 1u);
  EXPECT_EQ(b->counters().received, 1u);
}

TEST(TransportMem, FullQueueDropsAndCounts) {
  auto hub = MemBusHub::create(4);
  auto a = hub->attach("a"), b = hub->attach("b");
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_TRUE(a->send(frame(0x100, i)));
  EXPECT_EQ(b->counters().dropped, 6u);
  for (std::uint8_t i = 0; i < 4; ++i) EXPECT_EQ(recv(*b)->frame.data[0], i);  // the oldest four survive
  EXPECT_FALSE(recv(*b));
}

TEST(TransportMem, RejectsOutOfRangeFrames) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a");
  auto bad = a->send(frame(0x800));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, BusErrc::BadFrame);
  EXPECT_EQ(a->counters().errors, 1u);
}

TEST(TransportMem, PollFdBecomesReadableAndReceiveWaits) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  pollfd p{b->pollFd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  std::atomic<std::int64_t> sentAt{0};
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    sentAt = std::chrono::steady_clock::now().time_since_epoch().count();
    (void)a->send(frame(0x181));
  });
  auto got = recv(*b, 10s);  // blocks until the other thread's frame arrives
  const auto returnedAt = std::chrono::steady_clock::now().time_since_epoch().count();
  sender.join();
  ASSERT_TRUE(got);
  EXPECT_GE(returnedAt, sentAt.load());  // it returned because of the send, not before
  EXPECT_EQ(::poll(&p, 1, 0), 0);  // drained
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_FALSE(recv(*b, 30ms));  // times out
  EXPECT_GE(std::chrono::steady_clock::now() - t1, 30ms);
}

TEST(TransportMemFaults, DropAll) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.dropProbability = 1.0});
  ASSERT_TRUE(a->send(frame(1)));
  EXPECT_FALSE(recv(*b));
  hub->clearFaults();
  ASSERT_TRUE(a->send(frame(2)));
  EXPECT_EQ(recv(*b)->frame.id, 2u);
}

TEST(TransportMemFaults, DropAboutTheRequestedFraction) {
  auto hub = MemBusHub::create(100000);
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.dropProbability = 0.25, .seed = 42});
  for (int i = 0; i < 4000; ++i) ASSERT_TRUE(a->send(frame(1)));
  int n = 0;
  while (recv(*b)) ++n;
  EXPECT_NEAR(n, 3000, 120);  // binomial sd ~27
}

TEST(TransportMemFaults, DuplicateDeliversTwice) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.duplicateProbability = 1.0});
  ASSERT_TRUE(a->send(frame(5, 9)));
  EXPECT_EQ(recv(*b)->frame, frame(5, 9));
  EXPECT_EQ(recv(*b)->frame, frame(5, 9));
  EXPECT_FALSE(recv(*b));
}

TEST(TransportMemFaults, ReorderSwapsWithTheNextFrame) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.reorderProbability = 1.0});
  ASSERT_TRUE(a->send(frame(1)));
  EXPECT_FALSE(recv(*b));  // held back
  ASSERT_TRUE(a->send(frame(2)));
  EXPECT_EQ(recv(*b)->frame.id, 2u);
  EXPECT_EQ(recv(*b)->frame.id, 1u);
}

TEST(TransportMemFaults, CorruptFlipsExactlyOneDataBit) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.corruptProbability = 1.0, .seed = 7});
  for (int i = 0; i < 50; ++i) {
    const CanFrame sent = frame(0x181, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(a->send(sent));
    const CanFrame got = recv(*b)->frame;
    EXPECT_EQ(got.id, sent.id);
    int flipped = 0;
    for (std::size_t k = 0; k < 8; ++k) flipped += std::popcount(static_cast<unsigned>(got.data[k] ^ sent.data[k]));
    EXPECT_EQ(flipped, 1);
  }
}

TEST(TransportMemFaults, DelayHidesTheFrameUntilDue) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  hub->setFaults(MemFaults{.delay = 50ms});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(a->send(frame(3)));
  EXPECT_FALSE(recv(*b));
  auto got = recv(*b, 2s);
  ASSERT_TRUE(got);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 50ms);
}

TEST(TransportMemFaults, PredicateSelectsDeliveries) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b"), c = hub->attach("c");
  MemFaults f;
  f.dropProbability = 1.0;
  f.applies = [](std::string_view, std::string_view to, const CanFrame& fr) { return to == "b" && fr.id == 0x80; };
  hub->setFaults(f);
  ASSERT_TRUE(a->send(frame(0x80)));
  ASSERT_TRUE(a->send(frame(0x81)));
  EXPECT_EQ(recv(*b)->frame.id, 0x81u);  // SYNC to b lost
  EXPECT_EQ(recv(*c)->frame.id, 0x80u);
  EXPECT_EQ(recv(*c)->frame.id, 0x81u);
}

TEST(TransportMem, NamedHubsAreSharedWithinTheProcess) {
  auto a = MemBusHub::named("t-named")->attach("a");
  auto b = MemBusHub::named("t-named")->attach("b");
  ASSERT_TRUE(a->send(frame(0x700)));
  EXPECT_TRUE(recv(*b));
}

}  // namespace
}  // namespace adcs::protocol::transport

namespace adcs::protocol::transport {
namespace {

TEST(TransportMem, AsioWaiterWakesOnAFrame) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  boost::asio::io_context io;
  AsioBusWaiter waiter(io, *b);
  int wakes = 0;
  waiter.asyncWaitReadable([&](const boost::system::error_code& ec) { wakes += ec ? 0 : 1; });
  io.poll();
  EXPECT_EQ(wakes, 0);  // nothing to read yet
  ASSERT_TRUE(a->send(frame(0x181)));
  io.run_for(std::chrono::seconds(2));
  EXPECT_EQ(wakes, 1);
  EXPECT_TRUE(recv(*b));
}

}  // namespace
}  // namespace adcs::protocol::transport

namespace adcs::protocol::transport {
namespace {

TEST(TransportMem, HugeTimeoutDoesNotOverflow) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  ASSERT_TRUE(a->send(frame(0x42)));
  auto got = b->receive(std::chrono::nanoseconds::max());
  ASSERT_TRUE(got && got->has_value());
  EXPECT_EQ((*got)->frame.id, 0x42u);
}

}  // namespace
}  // namespace adcs::protocol::transport
