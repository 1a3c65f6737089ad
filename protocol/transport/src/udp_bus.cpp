#include "adcs/protocol/transport/udp_bus.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "adcs/protocol/transport/kernel_frame.hpp"
#include "internal.hpp"

namespace adcs::protocol::transport {

namespace {

// Datagram = 8-byte header + (for Frame) the 16-byte struct can_frame in host byte order (loopback only).
constexpr std::uint8_t kMagic[4] = {'A', 'C', 'A', 'N'};
constexpr std::uint8_t kVersion = 1;
enum : std::uint8_t { kFrame = 1, kHello = 2, kHelloAck = 3, kBye = 4 };
constexpr std::size_t kHeader = 8;
constexpr std::size_t kFrameDatagram = kHeader + sizeof(can_frame);
constexpr std::size_t kPendingMax = 4096;
constexpr std::int64_t kDrainPeriod_ns = 10'000'000;  // a send-only node learns new peers within 10 ms

constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

void putHeader(std::uint8_t* buf, std::uint8_t type) {
  std::memcpy(buf, kMagic, 4);
  buf[4] = kVersion;
  buf[5] = type;
  buf[6] = 0;
  buf[7] = 0;
}

}  // namespace

struct UdpBus::RxBatch {
  std::uint8_t buf[kRxBatch][kFrameDatagram + 1];
  sockaddr_in from[kRxBatch];
  iovec iov[kRxBatch];
  alignas(cmsghdr) char control[kRxBatch][kControlBytes];
  mmsghdr msgs[kRxBatch];
};

tl::expected<std::unique_ptr<UdpBus>, BusError> UdpBus::open(std::uint16_t basePort, BusOptions options) {
  const std::string name = "udp:" + std::to_string(basePort);
  if (basePort == 0 || basePort > 65535 - (kUdpBusSlots - 1)) {
    return tl::unexpected(BusError{BusErrc::BadUri, name + ": port must be 1.." + std::to_string(65535 - (kUdpBusSlots - 1)) +
                                                        " (the bus uses PORT..PORT+" + std::to_string(kUdpBusSlots - 1) + ")"});
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return tl::unexpected(BusError{BusErrc::SocketError, name + ": socket failed: " + detail::errnoText(errno)});
  const int one = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one)) < 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one)) < 0 ||
      (options.receiveBufferBytes > 0 &&
       ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receiveBufferBytes, sizeof(options.receiveBufferBytes)) < 0)) {
    const int err = errno;
    ::close(fd);
    return tl::unexpected(BusError{BusErrc::SocketError, name + ": setsockopt failed: " + detail::errnoText(err)});
  }
  std::uint16_t bound = 0;
  for (int slot = 0; slot < kUdpBusSlots; ++slot) {
    const auto port = static_cast<std::uint16_t>(basePort + slot);
    const sockaddr_in a = loopback(port);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) == 0) {
      bound = port;
      break;
    }
    if (errno != EADDRINUSE) {
      const int err = errno;
      ::close(fd);
      return tl::unexpected(BusError{BusErrc::SocketError, name + ": bind 127.0.0.1:" + std::to_string(port) +
                                                              " failed: " + detail::errnoText(err)});
    }
  }
  if (bound == 0) {
    ::close(fd);
    return tl::unexpected(BusError{BusErrc::AddressInUse, name + ": all " + std::to_string(kUdpBusSlots) +
                                                              " ports of this bus are in use (at most that many nodes)"});
  }
  if (options.log) {
    options.log(LogLevel::Warning,
                name + ": UDP loopback fallback in use, not SocketCAN (127.0.0.1:" + std::to_string(basePort) + ".." +
                    std::to_string(basePort + kUdpBusSlots - 1) + ", this node on " + std::to_string(bound) +
                    "; no arbitration, no error frames, no CAN timing)");
  }
  auto bus = std::unique_ptr<UdpBus>(new UdpBus(fd, basePort, bound, std::move(options)));
  // Discovery: every other port of the bus that cannot be bound is taken by a node already there; they
  // become peers at once and hear our HELLO (nodes that come later find us the same way).
  for (int slot = 0; slot < kUdpBusSlots; ++slot) {
    const auto port = static_cast<std::uint16_t>(basePort + slot);
    if (port == bound) continue;
    const int probe = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (probe < 0) break;
    const sockaddr_in a = loopback(port);
    const bool taken = ::bind(probe, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0 && errno == EADDRINUSE;
    ::close(probe);
    if (taken) {
      bus->peers_.push_back(port);
      bus->sendControl(kHello, port);
    }
  }
  return bus;
}

UdpBus::UdpBus(int fd, std::uint16_t basePort, std::uint16_t port, BusOptions options)
    : fd_(fd), basePort_(basePort), port_(port), options_(std::move(options)) {}

UdpBus::~UdpBus() {
  for (const auto peer : peers_) sendControl(kBye, peer);
  if (fd_ >= 0) ::close(fd_);
}

void UdpBus::sendControl(std::uint8_t type, std::uint16_t toPort) {
  std::uint8_t buf[kHeader];
  putHeader(buf, type);
  const sockaddr_in to = loopback(toPort);
  // Control datagrams are best effort: a lost HELLO is repaired by the first frame the peer sends us.
  [[maybe_unused]] const ssize_t n =
      ::sendto(fd_, buf, sizeof(buf), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
}

tl::expected<void, BusError> UdpBus::send(const CanFrame& frame) {
  auto raw = toKernelFrame(frame);
  if (!raw) {
    ++counters_.errors;
    return tl::unexpected(BusError{raw.error().code, uri() + ": " + raw.error().message});
  }
  if (const std::int64_t now = detail::monotonicNs(); now >= nextDrain_ns_) {
    nextDrain_ns_ = now + kDrainPeriod_ns;
    drainControl();
  }
  std::uint8_t buf[kFrameDatagram];
  putHeader(buf, kFrame);
  std::memcpy(buf + kHeader, &*raw, sizeof(can_frame));
  for (const auto peer : peers_) {
    const sockaddr_in to = loopback(peer);
    std::int64_t backoff_ns = std::chrono::nanoseconds(options_.sendBackoffInitial).count();
    for (int attempt = 0;; ++attempt) {
      const ssize_t n =
          options_.sendSyscall ? options_.sendSyscall(fd_, buf, sizeof(buf), &to, sizeof(to))
                               : ::sendto(fd_, buf, sizeof(buf), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
      if (n == static_cast<ssize_t>(sizeof(buf))) break;
      const int err = n < 0 ? errno : EIO;
      if (err == EINTR) continue;
      if (err == ECONNREFUSED) break;  // a peer that went away without BYE (ICMP port unreachable)
      if ((err == ENOBUFS || err == EAGAIN) && attempt < options_.sendRetries) {
        ++counters_.retries;
        detail::sleepNs(backoff_ns);
        backoff_ns = std::min(backoff_ns * 2, std::chrono::nanoseconds(options_.sendBackoffMax).count());
        continue;
      }
      ++counters_.errors;
      if (err == ENOBUFS || err == EAGAIN) {
        return tl::unexpected(BusError{BusErrc::BufferFull, uri() + ": send buffer full after " +
                                                                std::to_string(options_.sendRetries) + " retries"});
      }
      return tl::unexpected(BusError{BusErrc::SendFailed, uri() + ": sendto " + std::to_string(peer) + " failed: " +
                                                              detail::errnoText(err)});
    }
  }
  ++counters_.sent;
  return {};
}

// All frames to all peers with as few sendmmsg calls as possible (the plant's burst of sensor frames
// after SYNC is one system call); the same bounded ENOBUFS/EAGAIN retry as send().
tl::expected<std::size_t, BusError> UdpBus::sendBatch(std::span<const CanFrame> frames) {
  if (options_.sendSyscall) return Bus::sendBatch(frames);  // the test seam covers single sends
  if (const std::int64_t now = detail::monotonicNs(); now >= nextDrain_ns_) {
    nextDrain_ns_ = now + kDrainPeriod_ns;
    drainControl();
  }
  constexpr std::size_t kChunk = 64;
  std::uint8_t bufs[kChunk][kFrameDatagram];
  sockaddr_in to[kChunk];
  iovec iov[kChunk];
  mmsghdr msgs[kChunk];
  std::size_t done = 0;  // frames fully sent
  while (done < frames.size()) {
    // Fill a chunk with whole frames (each to every peer).
    std::size_t count = 0;
    std::size_t framesInChunk = 0;
    for (std::size_t f = done; f < frames.size(); ++f) {
      if (count + peers_.size() > kChunk && framesInChunk > 0) break;
      auto raw = toKernelFrame(frames[f]);
      if (!raw) {
        ++counters_.errors;
        if (framesInChunk == 0 && done > 0) return done;
        if (framesInChunk == 0) return tl::unexpected(BusError{raw.error().code, uri() + ": " + raw.error().message});
        break;
      }
      for (const auto peer : peers_) {
        if (count == kChunk) break;
        putHeader(bufs[count], kFrame);
        std::memcpy(bufs[count] + kHeader, &*raw, sizeof(can_frame));
        to[count] = loopback(peer);
        iov[count] = iovec{bufs[count], kFrameDatagram};
        msgs[count] = mmsghdr{};
        msgs[count].msg_hdr.msg_name = &to[count];
        msgs[count].msg_hdr.msg_namelen = sizeof(to[count]);
        msgs[count].msg_hdr.msg_iov = &iov[count];
        msgs[count].msg_hdr.msg_iovlen = 1;
        ++count;
      }
      ++framesInChunk;
    }
    std::size_t off = 0;
    std::int64_t backoff_ns = std::chrono::nanoseconds(options_.sendBackoffInitial).count();
    int attempt = 0;
    while (off < count) {
      const int r = ::sendmmsg(fd_, msgs + off, static_cast<unsigned>(count - off), MSG_DONTWAIT);
      if (r > 0) {
        off += static_cast<std::size_t>(r);
        continue;
      }
      const int err = r < 0 ? errno : EIO;
      if (err == EINTR) continue;
      if (err == ECONNREFUSED) {  // a peer gone without BYE: skip that datagram
        ++off;
        continue;
      }
      if ((err == ENOBUFS || err == EAGAIN) && attempt < options_.sendRetries) {
        ++attempt;
        ++counters_.retries;
        detail::sleepNs(backoff_ns);
        backoff_ns = std::min(backoff_ns * 2, std::chrono::nanoseconds(options_.sendBackoffMax).count());
        continue;
      }
      ++counters_.errors;
      if (done > 0) return done;
      return tl::unexpected(BusError{err == ENOBUFS || err == EAGAIN ? BusErrc::BufferFull : BusErrc::SendFailed,
                                     uri() + ": sendmmsg failed: " + detail::errnoText(err)});
    }
    done += framesInChunk;
    counters_.sent += framesInChunk;
  }
  return done;
}

// Reads every datagram that is waiting (up to kRxBatch per recvmmsg call): control datagrams update
// the peer list, frames that pass the filters are queued in pending_. Returns how many were read.
tl::expected<int, BusError> UdpBus::readBatch() {
  if (!rx_) rx_ = std::make_unique<RxBatch>();
  RxBatch& b = *rx_;
  for (int i = 0; i < kRxBatch; ++i) {
    b.iov[i] = iovec{b.buf[i], sizeof(b.buf[i])};
    b.msgs[i].msg_hdr = msghdr{};
    b.msgs[i].msg_hdr.msg_name = &b.from[i];
    b.msgs[i].msg_hdr.msg_namelen = sizeof(b.from[i]);
    b.msgs[i].msg_hdr.msg_iov = &b.iov[i];
    b.msgs[i].msg_hdr.msg_iovlen = 1;
    b.msgs[i].msg_hdr.msg_control = b.control[i];
    b.msgs[i].msg_hdr.msg_controllen = sizeof(b.control[i]);
    b.msgs[i].msg_len = 0;
  }
  const int n = ::recvmmsg(fd_, b.msgs, kRxBatch, MSG_DONTWAIT, nullptr);
  if (n < 0) {
    const int err = errno;
    if (err == EAGAIN || err == EINTR || err == ECONNREFUSED) return 0;
    ++counters_.errors;
    return tl::unexpected(BusError{BusErrc::ReceiveFailed, uri() + ": recvmmsg failed: " + detail::errnoText(err)});
  }
  for (int i = 0; i < n; ++i) handleDatagram(b.buf[i], b.msgs[i].msg_len, b.from[i], b.msgs[i].msg_hdr);
  return n;
}

void UdpBus::handleDatagram(const std::uint8_t* buf, std::size_t n, const sockaddr_in& from, msghdr& msg) {
  std::int64_t stamp = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      stamp = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t total = 0;
      std::memcpy(&total, CMSG_DATA(c), sizeof(total));
      counters_.dropped += static_cast<std::uint32_t>(total - lastOverflow_);
      lastOverflow_ = total;
    }
  }
  const std::uint16_t fromPort = ntohs(from.sin_port);
  const bool fromBus = from.sin_addr.s_addr == htonl(INADDR_LOOPBACK) && fromPort >= basePort_ &&
                       fromPort < basePort_ + kUdpBusSlots && fromPort != port_;
  if (!fromBus || n < kHeader || std::memcmp(buf, kMagic, 4) != 0 || buf[4] != kVersion) {
    ++counters_.errors;  // not one of ours: ignored
    return;
  }
  const bool known = std::find(peers_.begin(), peers_.end(), fromPort) != peers_.end();
  switch (buf[5]) {
    case kHello:
      if (!known) peers_.push_back(fromPort);
      sendControl(kHelloAck, fromPort);
      return;
    case kHelloAck:
      if (!known) peers_.push_back(fromPort);
      return;
    case kBye:
      peers_.erase(std::remove(peers_.begin(), peers_.end(), fromPort), peers_.end());
      return;
    case kFrame: break;
    default: ++counters_.errors; return;
  }
  if (n != kFrameDatagram) {
    ++counters_.errors;
    return;
  }
  if (!known) peers_.push_back(fromPort);  // we missed its HELLO
  can_frame raw{};
  std::memcpy(&raw, buf + kHeader, sizeof(raw));
  ReceivedFrame rf;
  rf.frame = fromKernelFrame(raw);
  rf.timestamp_ns = stamp != 0 ? stamp : detail::realtimeNs();
  if (!passes(rf.frame, filters_, errorMask_)) return;
  if (pending_.size() >= kPendingMax) {
    ++counters_.dropped;
    return;
  }
  pending_.push_back(rf);
}

void UdpBus::drainControl() {
  for (;;) {
    auto got = readBatch();
    if (!got || *got < kRxBatch) return;
  }
}

tl::expected<std::optional<ReceivedFrame>, BusError> UdpBus::receive(std::chrono::nanoseconds timeout) {
  const std::int64_t deadline = detail::deadlineAfter(timeout.count());
  for (;;) {
    while (!pending_.empty()) {
      const ReceivedFrame rf = pending_.front();
      pending_.pop_front();
      if (rf.frame.error) {
        ++counters_.errorFrames;
        ++counters_.errors;
        if (!options_.deliverErrorFrames) continue;
      }
      ++counters_.received;
      return std::optional<ReceivedFrame>{rf};
    }
    auto got = readBatch();
    if (!got) return tl::unexpected(got.error());
    if (*got > 0) continue;
    const std::int64_t remaining = deadline - detail::monotonicNs();
    if (remaining <= 0) return std::optional<ReceivedFrame>{};
    if (detail::waitReadable(fd_, remaining) < 0 && errno != EINTR) {
      ++counters_.errors;
      return tl::unexpected(BusError{BusErrc::ReceiveFailed, uri() + ": poll failed: " + detail::errnoText(errno)});
    }
  }
}

tl::expected<void, BusError> UdpBus::setFilters(std::span<const CanFilter> filters, std::uint32_t errorMask) {
  filters_.assign(filters.begin(), filters.end());
  errorMask_ = errorMask;
  return {};
}

}  // namespace adcs::protocol::transport
