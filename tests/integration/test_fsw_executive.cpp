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

TEST(FswSyncWatchdog, TwoStagesTripOnceEachAndRearmOnSync) {
  SyncWatchdog w(300, 1000);  // stage 1 after 300, stage 2 after 1000
  EXPECT_FALSE(w.check(10'000).silent);  // never armed before the first SYNC
  w.onSync(0);
  EXPECT_EQ(w.nextCheck_ns(), 301);
  auto e = w.check(300);
  EXPECT_FALSE(e.silent || e.lost);
  e = w.check(301);
  EXPECT_TRUE(e.silent);
  EXPECT_FALSE(e.lost);
  EXPECT_TRUE(w.silent());
  EXPECT_FALSE(w.lost());
  EXPECT_EQ(w.nextCheck_ns(), 1001);
  EXPECT_FALSE(w.check(900).silent);  // stage 1 only once
  e = w.check(1001);
  EXPECT_FALSE(e.silent);
  EXPECT_TRUE(e.lost);
  EXPECT_FALSE(w.check(5000).lost);  // stage 2 only once
  EXPECT_FALSE(w.nextCheck_ns().has_value());
  w.onSync(6000);  // the next SYNC re-arms both stages
  EXPECT_FALSE(w.silent());
  EXPECT_FALSE(w.lost());
  // A short silence (SYNCs lost at random) trips stage 1 only.
  EXPECT_TRUE(w.check(6400).silent);
  w.onSync(6450);
  const auto e2 = w.check(6700);
  EXPECT_FALSE(e2.silent || e2.lost);
  EXPECT_EQ(w.silences(), 2u);
  EXPECT_EQ(w.trips(), 1u);
}

TEST(FswSyncWatchdog, CoincidentStagesTripTogether) {
  SyncWatchdog w(500, 200);  // stage 2 never before stage 1 (lock-step: both the same wall time)
  w.onSync(0);
  const auto e = w.check(501);
  EXPECT_TRUE(e.silent);
  EXPECT_TRUE(e.lost);
  EXPECT_EQ(w.timeout_ns(), 500);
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
