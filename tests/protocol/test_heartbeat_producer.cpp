// protocol::HeartbeatProducer (CiA 301 heartbeat producer timer, docs/icd.md "Heartbeat timing").
#include <gtest/gtest.h>

#include <vector>

#include "adcs/protocol/heartbeat_producer.hpp"

namespace {
using adcs::protocol::HeartbeatProducer;
constexpr std::int64_t kMs = 1'000'000;

// The times at which due() fires when polled every `step` from 0 to `end`.
std::vector<std::int64_t> fires(HeartbeatProducer& hb, std::int64_t from, std::int64_t end, std::int64_t step) {
  std::vector<std::int64_t> out;
  for (std::int64_t t = from; t <= end; t += step) {
    if (hb.due(t)) out.push_back(t);
  }
  return out;
}

TEST(HeartbeatProducer, FirstOnePeriodAfterBootUpThenEveryPeriod) {
  HeartbeatProducer hb(1000);
  hb.restart(0);
  EXPECT_EQ(fires(hb, 0, 3500 * kMs, kMs), (std::vector<std::int64_t>{1000 * kMs, 2000 * kMs, 3000 * kMs}));
}

TEST(HeartbeatProducer, KeepsItsGridWhenPolledLateAndNeverBursts) {
  HeartbeatProducer hb(1000);
  hb.restart(0);
  EXPECT_FALSE(hb.due(999 * kMs));
  EXPECT_TRUE(hb.due(1030 * kMs));   // polled 30 ms late
  EXPECT_EQ(*hb.next_ns(), 2000 * kMs);  // the grid, not 2030 ms
  EXPECT_TRUE(hb.due(5500 * kMs));   // a stall of several periods: one heartbeat, not four
  EXPECT_FALSE(hb.due(5500 * kMs));
  EXPECT_EQ(*hb.next_ns(), 6500 * kMs);
}

TEST(HeartbeatProducer, NewPeriodTakesEffectAtOnceAndZeroStopsIt) {
  HeartbeatProducer hb(1000);
  hb.restart(0);
  hb.setPeriod_ms(500, 1200 * kMs);
  EXPECT_EQ(hb.period_ms(), 500);
  EXPECT_EQ(fires(hb, 1200 * kMs, 2800 * kMs, kMs), (std::vector<std::int64_t>{1700 * kMs, 2200 * kMs, 2700 * kMs}));
  hb.setPeriod_ms(0, 2800 * kMs);
  EXPECT_FALSE(hb.running());
  EXPECT_TRUE(fires(hb, 2800 * kMs, 10'000 * kMs, kMs).empty());
  hb.restart(10'000 * kMs);  // off stays off after a restart
  EXPECT_FALSE(hb.running());
  hb.setPeriod_ms(1000, 10'000 * kMs);
  EXPECT_EQ(*hb.next_ns(), 11'000 * kMs);
}

TEST(HeartbeatProducer, StartAtFiresAtThatTime) {
  HeartbeatProducer hb(1000);
  EXPECT_FALSE(hb.running());  // nothing before a time base exists (lock-step before the first SYNC)
  EXPECT_FALSE(hb.due(5000 * kMs));
  hb.startAt(0);
  EXPECT_EQ(fires(hb, 0, 2000 * kMs, 100 * kMs), (std::vector<std::int64_t>{0, 1000 * kMs, 2000 * kMs}));
  hb.halt();
  EXPECT_FALSE(hb.due(3000 * kMs));
}
}  // namespace
