// UDP loopback fallback: two nodes in one process and a node in a forked child process, peer discovery
// (late joiner, BYE), filters, kernel timestamps, the announcement, full buses, foreign datagrams.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::protocol::transport {
namespace {

using namespace std::chrono_literals;

// Each test uses its own bus, in 20000..29999 (below the ephemeral range and away from the default
// 47400 that other suites use): a block of 16 ports, chosen from the pid and checked free by bind probes,
// so parallel ctest processes do not meet.
bool blockFree(std::uint16_t base) {
  for (int i = 0; i < kUdpBusSlots; ++i) {
    const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(base + i));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) == 0;
    ::close(s);
    if (!ok) return false;
  }
  return true;
}

std::uint16_t testPort(int offset) {
  constexpr int kBlocks = 10000 / kUdpBusSlots;
  const int start = (::getpid() * 37 + offset * 101) % kBlocks;
  for (int k = 0; k < kBlocks; ++k) {
    const auto base = static_cast<std::uint16_t>(20000 + ((start + k) % kBlocks) * kUdpBusSlots);
    if (blockFree(base)) return base;
  }
  return 20000;
}

BusOptions quietOptions(std::vector<std::string>* lines = nullptr) {
  BusOptions o;
  o.log = [lines](LogLevel, std::string_view l) {
    if (lines) lines->emplace_back(l);
  };
  return o;
}

CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.dlc = 3;
  f.data = {b0, 0x22, 0x33};
  return f;
}

// Receives until a frame arrives (control datagrams are consumed on the way) or `t` passes.
std::optional<ReceivedFrame> recv(Bus& b, std::chrono::nanoseconds t = 1s) {
  auto r = b.receive(t);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? *r : std::nullopt;
}

TEST(TransportUdp, TwoNodesExchangeFramesBothWays) {
  std::vector<std::string> log;
  const auto port = testPort(1);
  auto a = UdpBus::open(port, quietOptions(&log));
  ASSERT_TRUE(a) << a.error().message;
  auto b = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ((*a)->boundPort(), port);
  EXPECT_EQ((*b)->boundPort(), port + 1);
  // The fallback always announces itself.
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("UDP loopback fallback"), std::string::npos);
  EXPECT_NE(log[0].find("127.0.0.1"), std::string::npos);

  ASSERT_TRUE((*b)->send(frame(0x181, 1)));  // b learned a from the HELLO-ACK? not yet read: a got b's HELLO
  auto got = recv(**a);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame, frame(0x181, 1));
  ASSERT_TRUE((*a)->send(frame(0x201, 2)));
  got = recv(**b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame, frame(0x201, 2));
  EXPECT_EQ((*a)->peerCount(), 1u);
  EXPECT_EQ((*b)->peerCount(), 1u);
  EXPECT_EQ((*a)->counters().sent, 1u);
  EXPECT_EQ((*a)->counters().received, 1u);
  // Kernel receive timestamp on CLOCK_REALTIME, close to now.
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  const std::int64_t now_ns = now.tv_sec * 1'000'000'000LL + now.tv_nsec;
  EXPECT_LE(got->timestamp_ns, now_ns);
  EXPECT_GT(got->timestamp_ns, now_ns - 2'000'000'000LL);
  EXPECT_EQ((*a)->uri(), "udp:" + std::to_string(port));
}

TEST(TransportUdp, FlagsRtrExtendedAndErrorFramesSurvive) {
  const auto port = testPort(2);
  auto a = UdpBus::open(port, quietOptions());
  auto b = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(a && b);
  ASSERT_TRUE((*b)->receive(0ns));  // b reads a's HELLO-ACK: both know each other
  CanFrame ext = frame(0x1ABCDE, 9);
  ext.extended = true;
  CanFrame rtr;
  rtr.id = 0x701;
  rtr.rtr = true;
  rtr.dlc = 1;
  CanFrame err;
  err.error = true;
  err.id = 0x80;
  err.dlc = 8;
  for (const auto& f : {ext, rtr, err}) ASSERT_TRUE((*a)->send(f));
  EXPECT_EQ(recv(**b)->frame, ext);
  EXPECT_EQ(recv(**b)->frame, rtr);
  EXPECT_EQ(recv(**b)->frame, err);
  EXPECT_EQ((*b)->counters().errorFrames, 1u);
}

TEST(TransportUdp, FiltersApply) {
  const auto port = testPort(3);
  auto a = UdpBus::open(port, quietOptions());
  auto b = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(a && b);
  const CanFilter f[] = {CanFilter::standardId(0x080)};
  ASSERT_TRUE((*b)->setFilters(f, 0));
  (void)(*b)->receive(0ns);
  ASSERT_TRUE((*a)->send(frame(0x081, 0)));
  ASSERT_TRUE((*a)->send(frame(0x080, 0)));
  auto got = recv(**b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame.id, 0x080u);
  EXPECT_FALSE(recv(**b, 20ms));
}

TEST(TransportUdp, LateJoinerAndLeaverAreTracked) {
  const auto port = testPort(4);
  auto a = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(a);
  {
    auto b = UdpBus::open(port, quietOptions());
    ASSERT_TRUE(b);
    EXPECT_FALSE(recv(**a, 20ms));  // consumes b's HELLO
    EXPECT_EQ((*a)->peerCount(), 1u);
    auto c = UdpBus::open(port, quietOptions());
    ASSERT_TRUE(c);
    ASSERT_TRUE((*c)->receive(50ms));  // HELLO-ACKs from a and b
    ASSERT_TRUE((*c)->receive(50ms));
    EXPECT_EQ((*c)->peerCount(), 2u);
    ASSERT_TRUE((*c)->send(frame(0x300, 3)));
    EXPECT_EQ(recv(**a)->frame.id, 0x300u);
    EXPECT_EQ(recv(**b)->frame.id, 0x300u);
  }
  EXPECT_FALSE(recv(**a, 20ms));  // BYEs
  EXPECT_EQ((*a)->peerCount(), 0u);
}

TEST(TransportUdp, SendOnlyNodeLearnsPeersWithoutCallingReceive) {
  const auto port = testPort(5);
  auto sender = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(sender);
  auto listener = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(listener);
  // The sender never calls receive(): send() drains control datagrams (at most every 10 ms).
  std::optional<ReceivedFrame> got;
  for (int i = 0; i < 50 && !got; ++i) {
    ASSERT_TRUE((*sender)->send(frame(0x100, static_cast<std::uint8_t>(i))));
    got = recv(**listener, 5ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(got->frame.id, 0x100u);
}

TEST(TransportUdp, FrameBetweenProcesses) {
  const auto port = testPort(6);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: echo one frame back with id + 1, then exit with 0 on success.
    auto bus = UdpBus::open(port, quietOptions());
    if (!bus) ::_exit(2);
    for (int i = 0; i < 500; ++i) {
      auto r = (*bus)->receive(10ms);
      if (!r) ::_exit(3);
      if (r->has_value()) {
        CanFrame f = (*r)->frame;
        f.id += 1;
        ::_exit((*bus)->send(f) ? 0 : 4);
      }
    }
    ::_exit(5);
  }
  auto bus = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(bus) << bus.error().message;
  std::optional<ReceivedFrame> echo;
  for (int i = 0; i < 200 && !echo; ++i) {
    ASSERT_TRUE((*bus)->send(frame(0x180, 0x42)));
    echo = recv(**bus, 10ms);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->frame, frame(0x181, 0x42));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST(TransportUdp, FullBusAndBadPortAreErrors) {
  const auto port = testPort(7);
  std::vector<std::unique_ptr<UdpBus>> nodes;
  for (int i = 0; i < kUdpBusSlots; ++i) {
    auto n = UdpBus::open(port, quietOptions());
    ASSERT_TRUE(n) << n.error().message;
    nodes.push_back(std::move(*n));
  }
  auto extra = UdpBus::open(port, quietOptions());
  ASSERT_FALSE(extra);
  EXPECT_EQ(extra.error().code, BusErrc::AddressInUse);
  EXPECT_EQ(extra.error().message.find('\n'), std::string::npos);
  EXPECT_EQ(UdpBus::open(0, quietOptions()).error().code, BusErrc::BadUri);
  EXPECT_EQ(UdpBus::open(65530, quietOptions()).error().code, BusErrc::BadUri);
}

TEST(TransportUdp, ForeignDatagramsAreIgnored) {
  const auto port = testPort(8);
  auto a = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(a);
  // From a socket outside the bus's port range: must not be delivered.
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char junk[24] = {'A', 'C', 'A', 'N', 1, 1};
  ASSERT_EQ(::sendto(s, junk, sizeof(junk), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)), 24);
  ::close(s);
  EXPECT_FALSE(recv(**a, 20ms));
  EXPECT_EQ((*a)->counters().errors, 1u);
  EXPECT_EQ((*a)->peerCount(), 0u);
}

}  // namespace
}  // namespace adcs::protocol::transport

namespace adcs::protocol::transport {
namespace {

// The bounded ENOBUFS/EAGAIN retry (same logic as SocketCAN's), driven through the send seam.
TEST(TransportUdp, SendRetriesAreBoundedAndCounted) {
  const auto port = testPort(9);
  int failuresLeft = 3;
  BusOptions o = quietOptions();
  o.sendRetries = 5;
  o.sendBackoffInitial = std::chrono::microseconds(10);
  o.sendSyscall = [&failuresLeft](int fd, const void* data, std::size_t size, const void* to, unsigned toSize) -> long {
    if (failuresLeft > 0) {
      --failuresLeft;
      errno = ENOBUFS;
      return -1;
    }
    return ::sendto(fd, data, size, 0, static_cast<const sockaddr*>(to), toSize);
  };
  auto b = UdpBus::open(port, quietOptions());
  auto a = UdpBus::open(port, o);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE((*a)->send(frame(0x181, 1)));
  EXPECT_EQ((*a)->counters().retries, 3u);
  EXPECT_EQ(recv(**b)->frame.id, 0x181u);

  failuresLeft = 1000;  // persists: give up after sendRetries with BufferFull
  const auto t0 = std::chrono::steady_clock::now();
  auto r = (*a)->send(frame(0x181, 2));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, BusErrc::BufferFull);
  EXPECT_EQ((*a)->counters().retries, 3u + 5u);
  EXPECT_EQ((*a)->counters().errors, 1u);
  EXPECT_EQ(failuresLeft, 1000 - 6);  // first try + 5 retries
  // back-off 10+20+40+80+160 us at least
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::microseconds(310));
}

}  // namespace
}  // namespace adcs::protocol::transport

namespace adcs::protocol::transport {
namespace {

TEST(TransportUdp, SendBatchReachesEveryPeerInOrder) {
  const auto port = testPort(10);
  auto a = UdpBus::open(port, quietOptions());
  auto b = UdpBus::open(port, quietOptions());
  auto c = UdpBus::open(port, quietOptions());
  ASSERT_TRUE(a && b && c);
  ASSERT_FALSE((*a)->receive(20ms).value());  // HELLOs from b and c
  EXPECT_EQ((*a)->peerCount(), 2u);
  std::vector<CanFrame> burst;
  for (std::uint8_t i = 0; i < 40; ++i) burst.push_back(frame(0x180u + i, i));  // 80 datagrams: two chunks
  auto sent = (*a)->sendBatch(burst);
  ASSERT_TRUE(sent) << sent.error().message;
  EXPECT_EQ(*sent, burst.size());
  EXPECT_EQ((*a)->counters().sent, burst.size());
  for (auto* rx : {b->get(), c->get()}) {
    for (const auto& want : burst) {
      auto got = recv(*rx);
      ASSERT_TRUE(got);
      EXPECT_EQ(got->frame, want);
    }
  }
  // A bad frame stops the batch: the frames before it are sent and counted.
  std::vector<CanFrame> withBad = {frame(0x100, 1), frame(0x800, 2), frame(0x101, 3)};
  sent = (*a)->sendBatch(withBad);
  ASSERT_TRUE(sent);
  EXPECT_EQ(*sent, 1u);
  EXPECT_EQ(recv(**b)->frame, frame(0x100, 1));
  EXPECT_FALSE(recv(**b, 20ms));
  auto firstBad = (*a)->sendBatch(std::span<const CanFrame>(withBad).subspan(1));
  ASSERT_FALSE(firstBad);
  EXPECT_EQ(firstBad.error().code, BusErrc::BadFrame);
}

}  // namespace
}  // namespace adcs::protocol::transport
