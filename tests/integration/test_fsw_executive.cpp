// The SYNC-driven executive bookkeeping and the watchdogs of adcs-fsw.
#include <gtest/gtest.h>

#include "adcs/fsw/cycle_collector.hpp"
#include "adcs/fsw/watchdogs.hpp"

using namespace adcs::fsw;

TEST(FswCycleCollector, CycleIsDueWhenAllExpectedPdosCarryItsCounter) {
  CycleCollector c(0b111u, 50'000'000);
  EXPECT_FALSE(c.onSync(7, 0).has_value());
  EXPECT_TRUE(c.onPdo(0, 7));
  EXPECT_FALSE(c.onPdo(1, 6));  // stale counter: dropped, never used for cycle 7
  EXPECT_EQ(c.counters().stalePdos, 1u);
  EXPECT_TRUE(c.onPdo(1, 7));
  EXPECT_FALSE(c.due(1'000));
  EXPECT_TRUE(c.onPdo(2, 7));
  EXPECT_TRUE(c.due(1'000));
  const auto closed = c.close(1'000);
  ASSERT_TRUE(closed.has_value());
  EXPECT_EQ(closed->syncCounter, 7);
  EXPECT_EQ(closed->missingMask, 0u);
  EXPECT_FALSE(closed->atDeadline);
  EXPECT_FALSE(c.open());
}

TEST(FswCycleCollector, DeadlineClosesWithMissingDataMarked) {
  CycleCollector c(0b11u, 50'000'000);
  c.onSync(1, 1'000'000);
  c.onPdo(0, 1);
  EXPECT_FALSE(c.due(50'999'999));
  EXPECT_EQ(c.deadline_ns().value(), 51'000'000);
  EXPECT_TRUE(c.due(51'000'000));
  const auto closed = c.close(51'000'000);
  ASSERT_TRUE(closed.has_value());
  EXPECT_EQ(closed->receivedMask, 0b01u);
  EXPECT_EQ(closed->missingMask, 0b10u);
  EXPECT_TRUE(closed->atDeadline);
  EXPECT_EQ(c.counters().deadlineClosed, 1u);
  // A late PDO of the closed cycle is stale.
  EXPECT_FALSE(c.onPdo(1, 1));
  EXPECT_EQ(c.counters().stalePdos, 1u);
}

TEST(FswCycleCollector, SyncBeforeStepIsAnOverrunAndReturnsThePreviousCycle) {
  CycleCollector c(0b1u, 50'000'000);
  c.onSync(1, 0);
  const auto prev = c.onSync(2, 10);
  ASSERT_TRUE(prev.has_value());
  EXPECT_EQ(prev->syncCounter, 1);
  EXPECT_EQ(prev->missingMask, 1u);
  EXPECT_EQ(c.counters().overrun, 1u);
  EXPECT_TRUE(c.onPdo(0, 2));
  EXPECT_EQ(c.close(20)->cycleIndex, 1u);
}

TEST(FswCycleCollector, DuplicatePdoKeepsTheFirst) {
  CycleCollector c(0b11u, 1);
  c.onSync(3, 0);
  EXPECT_TRUE(c.onPdo(0, 3));
  EXPECT_FALSE(c.onPdo(0, 3));
  EXPECT_EQ(c.counters().duplicatePdos, 1u);
}

TEST(FswSyncWatchdog, TripsOnceAfterTimeoutAndRearmsOnSync) {
  SyncWatchdog w(500);
  EXPECT_FALSE(w.check(10'000));  // never armed before the first SYNC
  w.onSync(0);
  EXPECT_FALSE(w.check(500));
  EXPECT_TRUE(w.check(501));
  EXPECT_FALSE(w.check(900));  // only once
  EXPECT_TRUE(w.lost());
  w.onSync(1000);
  EXPECT_FALSE(w.lost());
  EXPECT_TRUE(w.check(1501));
  EXPECT_EQ(w.trips(), 2u);
}

TEST(FswHeartbeatMonitor, LostAndRegainedTransitions) {
  HeartbeatMonitor m(3'000);
  m.arm(2, 0);
  EXPECT_TRUE(m.alive(2));
  EXPECT_FALSE(m.check(2, 3'000).lost);
  EXPECT_TRUE(m.check(2, 3'001).lost);
  EXPECT_FALSE(m.alive(2));
  EXPECT_FALSE(m.check(2, 9'000).lost);  // once
  EXPECT_TRUE(m.onHeartbeat(2, 9'500).regained);
  EXPECT_TRUE(m.alive(2));
  EXPECT_EQ(m.losses(2), 1u);
  EXPECT_FALSE(m.alive(5));  // never armed
}
