// SYNC counter tracking, the bus-load budget, and the candump text forms.
#include <gtest/gtest.h>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/schedule.hpp"
#include "adcs/protocol/sync_tracker.hpp"
#include "test_helpers.hpp"

namespace adcs::protocol {
namespace {

TEST(ProtocolSync, InSequenceAndWrapAt240) {
  SyncTracker t;
  EXPECT_EQ(t.onSync(238).event, SyncEvent::First);
  EXPECT_EQ(t.onSync(239).event, SyncEvent::InSequence);
  EXPECT_EQ(t.onSync(240).event, SyncEvent::InSequence);
  EXPECT_EQ(t.onSync(1).event, SyncEvent::InSequence);  // CiA 301: 240 wraps to 1, never 0
  EXPECT_EQ(*t.current(), 1);
}

TEST(ProtocolSync, RepeatedSkippedStaleInvalid) {
  SyncTracker t;
  t.onSync(10);
  EXPECT_EQ(t.onSync(10), (SyncCheck{SyncEvent::Repeated, 0}));
  EXPECT_EQ(t.onSync(13), (SyncCheck{SyncEvent::Skipped, 2}));
  EXPECT_EQ(*t.current(), 13);
  EXPECT_EQ(t.onSync(12), (SyncCheck{SyncEvent::Stale, 0}));
  EXPECT_EQ(*t.current(), 13);  // a stale SYNC does not move the tracker back
  EXPECT_EQ(t.onSync(0).event, SyncEvent::Invalid);
  EXPECT_EQ(t.onSync(241).event, SyncEvent::Invalid);
  EXPECT_EQ(t.onSync(14).event, SyncEvent::InSequence);
  EXPECT_EQ(t.onSync(3).event, SyncEvent::Stale);  // 11 behind: an old SYNC, not 229 lost ones
  t.reset();
  t.onSync(238);
  EXPECT_EQ(t.onSync(3), (SyncCheck{SyncEvent::Skipped, 4}));  // across the wrap: 239, 240, 1, 2 lost
  t.reset();
  EXPECT_EQ(t.onSync(100).event, SyncEvent::First);
}

TEST(ProtocolSync, FrameCounterAgainstCurrentSync) {
  EXPECT_EQ(checkFrameCounter(7, 7), FrameCounterCheck::Current);
  EXPECT_EQ(checkFrameCounter(6, 7), FrameCounterCheck::Stale);
  EXPECT_EQ(checkFrameCounter(240, 1), FrameCounterCheck::Stale);
  EXPECT_EQ(checkFrameCounter(8, 7), FrameCounterCheck::Future);
  EXPECT_EQ(checkFrameCounter(1, 240), FrameCounterCheck::Future);
  EXPECT_EQ(checkFrameCounter(0, 7), FrameCounterCheck::Invalid);
  EXPECT_EQ(checkFrameCounter(7, 0), FrameCounterCheck::Invalid);
}

TEST(ProtocolSchedule, WorstCaseFrameBitsMatchDavis2007) {
  // Davis et al. 2007 eq. (2) with g = 34: 135 bits for 8 data bytes, 65 bits for 1 byte.
  EXPECT_EQ(worstCaseFrameBits(8), 135u);
  EXPECT_EQ(worstCaseFrameBits(1), 65u);
  EXPECT_EQ(worstCaseFrameBits(0), 55u);
  EXPECT_EQ(nominalFrameBits(8), 111u);
}

TEST(ProtocolSchedule, BusLoadUnderTenPercentAt250kbit) {
  const auto s = icdSchedule();
  const auto cyclic = busLoad(s, 250e3, false);
  const auto withSporadic = busLoad(s, 250e3, true);
  EXPECT_LT(cyclic.fraction, 0.10);
  EXPECT_LT(withSporadic.fraction, 0.10);
  EXPECT_GT(cyclic.fraction, 0.0);
  // Every cyclic frame of the schedule is a frame of the ICD with the DLC the codec uses.
  for (const auto& f : s) {
    ASSERT_TRUE(expectedDlc(f.cobId).has_value()) << f.name;
    EXPECT_EQ(*expectedDlc(f.cobId), f.dlc) << f.name;
  }
  // Hand count of the 10 Hz set: SYNC 65 + 10 x 135 (8-byte frames) + 95 (4-byte IMU temperature).
  double tenHz = 0;
  for (const auto& f : s) {
    if (!f.sporadic && f.rate_Hz == 10.0) tenHz += worstCaseFrameBits(f.dlc);
  }
  EXPECT_EQ(tenHz, 65.0 + 10 * 135.0 + 95.0);
}

TEST(ProtocolFrameText, ParsesCandumpLinesAndBareFrames) {
  auto a = parseFrameText("(1700000000.123456) vcan0 191#6400CEFF97000107");
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(*a->timestamp_s, 1700000000.123456);
  EXPECT_EQ(a->interface, "vcan0");
  EXPECT_EQ(a->frame.id, 0x191u);
  EXPECT_EQ(a->frame.dlc, 8);
  auto b = parseFrameText("  080#05 \n");
  ASSERT_TRUE(b.has_value());
  EXPECT_FALSE(b->timestamp_s.has_value());
  EXPECT_EQ(b->frame.data[0], 5);
  auto e = parseFrameText("12345678#");
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(e->frame.extended);
  EXPECT_EQ(e->frame.dlc, 0);
  auto r = parseFrameText("123#R3");
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->frame.rtr);
  EXPECT_EQ(r->frame.dlc, 3);
}

TEST(ProtocolFrameText, RejectsGarbage) {
  for (const char* bad : {"", "#", "12#00", "1234#00", "800#00", "123#0", "123#GG", "123#000102030405060708",
                          "123##0", "(abc) vcan0 123#00", "(1.0)", "(1.0) vcan0", "123#0102_9", "123#R9",
                          "3FFFFFFF1#00"}) {
    EXPECT_FALSE(parseFrameText(bad).has_value()) << bad;
  }
}

TEST(ProtocolFrameText, FormatRoundTrip) {
  for (const char* text : {"080#05", "191#6400CEFF97000107", "12345678#DEAD", "123#R", "123#R8", "20000004#0004000000000000",
                           "191#0102030405060708_C", "700#"}) {
    auto p = parseFrameText(text);
    ASSERT_TRUE(p.has_value()) << text;
    EXPECT_EQ(formatFrameText(p->frame), text);
  }
  EXPECT_EQ(formatCandumpLine(encode(Sync{3}), 1'700'000'000'123'456'789, "vcan0"), "(1700000000.123456) vcan0 080#03");
}

}  // namespace
}  // namespace adcs::protocol
