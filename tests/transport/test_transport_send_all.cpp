// sendAllSkippingFailures (bus.hpp): the cycle's frames go out in order through sendBatch; a frame the
// transport refuses is reported and skipped, and the frames after it are still sent.
#include <gtest/gtest.h>

#include <vector>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::protocol::transport {
namespace {

// A bus that refuses frames with one ID and records what it sent, through the default sendBatch
// (send() each, an error only for the first frame) or a batching one that stops at the bad frame.
class RefusingBus final : public Bus {
 public:
  RefusingBus(std::uint32_t refusedId, bool batching) : refused_(refusedId), batching_(batching) {}
  tl::expected<void, BusError> send(const CanFrame& f) override {
    if (f.id == refused_) return tl::unexpected(BusError{BusErrc::SendFailed, "refused"});
    sent.push_back(f.id);
    return {};
  }
  tl::expected<std::size_t, BusError> sendBatch(std::span<const CanFrame> frames) override {
    ++batches;
    if (!batching_) return Bus::sendBatch(frames);
    std::size_t n = 0;
    for (const auto& f : frames) {
      if (f.id == refused_) break;
      sent.push_back(f.id);
      ++n;
    }
    if (n == 0) return tl::unexpected(BusError{BusErrc::SendFailed, "refused"});
    return n;
  }
  tl::expected<std::optional<ReceivedFrame>, BusError> receive(std::chrono::nanoseconds) override {
    return std::optional<ReceivedFrame>{};
  }
  tl::expected<void, BusError> setFilters(std::span<const CanFilter>, std::uint32_t) override { return {}; }
  BusCounters counters() const override { return {}; }
  int pollFd() const override { return -1; }
  std::string uri() const override { return "test:refusing"; }

  std::vector<std::uint32_t> sent;
  int batches{0};

 private:
  std::uint32_t refused_;
  bool batching_;
};

std::vector<CanFrame> frames(std::initializer_list<std::uint32_t> ids) {
  std::vector<CanFrame> out;
  for (auto id : ids) {
    CanFrame f;
    f.id = id;
    out.push_back(f);
  }
  return out;
}

TEST(TransportSendAll, OneBatchWhenNothingFails) {
  RefusingBus bus(0x7FF, true);
  const auto fs = frames({0x080, 0x181, 0x281, 0x213});
  int failures = 0;
  EXPECT_EQ(sendAllSkippingFailures(bus, fs, [&](const CanFrame&, const BusError&) { ++failures; }), 4U);
  EXPECT_EQ(bus.sent, (std::vector<std::uint32_t>{0x080, 0x181, 0x281, 0x213}));
  EXPECT_EQ(bus.batches, 1);
  EXPECT_EQ(failures, 0);
}

TEST(TransportSendAll, AFailedFrameIsReportedAndTheRestStillGoOutInOrder) {
  for (const bool batching : {true, false}) {
    RefusingBus bus(0x281, batching);
    const auto fs = frames({0x080, 0x181, 0x281, 0x213, 0x281, 0x710});
    std::vector<std::uint32_t> failed;
    const std::size_t n = sendAllSkippingFailures(bus, fs, [&](const CanFrame& f, const BusError& e) {
      failed.push_back(f.id);
      EXPECT_EQ(e.code, BusErrc::SendFailed);
    });
    EXPECT_EQ(n, 4U) << "batching " << batching;
    EXPECT_EQ(bus.sent, (std::vector<std::uint32_t>{0x080, 0x181, 0x213, 0x710})) << "batching " << batching;
    EXPECT_EQ(failed, (std::vector<std::uint32_t>{0x281, 0x281})) << "batching " << batching;
  }
}

TEST(TransportSendAll, EveryFrameRefusedSendsNothingAndReportsEach) {
  RefusingBus bus(0x080, true);
  const auto fs = frames({0x080, 0x080});
  int failures = 0;
  EXPECT_EQ(sendAllSkippingFailures(bus, fs, [&](const CanFrame&, const BusError&) { ++failures; }), 0U);
  EXPECT_EQ(failures, 2);
  EXPECT_EQ(sendAllSkippingFailures(bus, {}, nullptr), 0U);
}

}  // namespace
}  // namespace adcs::protocol::transport
