// The OD table says where every value lives (docs/icd.md OD table "lives in"): the table (const), a
// flight/core parameter, the last PDO, or a typed binding to adcs-fsw's state (OdEntry::app). adcs-fsw
// dispatches on that binding only, so an entry without one would answer 0x06010000 at run time; here
// such a table fails first.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <utility>

#include "adcs/protocol/object_dictionary.hpp"

namespace {
namespace p = adcs::protocol;

TEST(OdBindings, EveryNonConstAdcsEntryLivesSomewhere) {
  for (const auto& e : p::adcsObjectDictionary()) {
    SCOPED_TRACE(std::string(e.name));
    if (e.access == p::OdAccess::Const) {
      EXPECT_EQ(e.app, p::OdApp::None);
      EXPECT_TRUE(e.flightParameter.empty());
      continue;
    }
    const int homes = (e.app != p::OdApp::None ? 1 : 0) + (e.flightParameter.empty() ? 0 : 1) + (e.pdoMappable ? 1 : 0);
    // A mapped object of the fault-counter frame is both a PDO field (read back from the last frame)
    // and bound to its counter or the SYNC counter (how the frame is packed).
    const bool frameField = e.pdoMappable && (e.app == p::OdApp::FaultCounter || e.app == p::OdApp::CycleSyncCounter);
    EXPECT_EQ(homes, frameField ? 2 : 1);
  }
}

TEST(OdBindings, EachBindingNamesOneEntry) {
  // (app, slot) -> entries; the fault counters sit in 0x2210 and in the frame's record 0x2484.
  std::map<std::pair<p::OdApp, std::uint8_t>, std::set<std::uint16_t>> seen;
  for (const auto& e : p::adcsObjectDictionary()) {
    if (e.app == p::OdApp::None) continue;
    const std::pair<p::OdApp, std::uint8_t> k{e.app, e.slot};
    EXPECT_TRUE(seen[k].insert(e.index).second) << e.name << ": a second entry of the same index with its binding";
  }
  for (const auto& [k, indices] : seen) {
    if (k.first == p::OdApp::FaultCounter) {
      EXPECT_EQ(indices, (std::set<std::uint16_t>{0x2210, 0x2484}));
    } else {
      EXPECT_EQ(indices.size(), 1u) << p::toString(k.first);
    }
  }
  // The array bindings cover their arrays: 8 error-history entries, 5 consumer heartbeats, 4 q_RO.
  const auto slots = [&](p::OdApp a) {
    std::size_t n = 0;
    for (const auto& [k, _] : seen) n += k.first == a ? 1 : 0;
    return n;
  };
  EXPECT_EQ(slots(p::OdApp::ErrorHistory), p::od::kErrorHistoryDepth);
  EXPECT_EQ(slots(p::OdApp::ConsumerHeartbeat), p::od::kConsumerHeartbeatEntries);
  EXPECT_EQ(slots(p::OdApp::ProfileQuaternion), 4u);
  EXPECT_EQ(slots(p::OdApp::FaultCounter), p::kAdcsFaultCounterCount);
}

TEST(OdBindings, NamedAddressesAreTheBoundEntries) {
  // The od:: constants other code uses name the entries the bindings name.
  const auto od = p::adcsObjectDictionary();
  const auto app = [&](p::SdoAddress a) {
    const p::OdEntry* e = p::findOdEntry(od, a);
    return e != nullptr ? e->app : p::OdApp::None;
  };
  EXPECT_EQ(app(p::od::kSensorTimeout), p::OdApp::SensorTimeout);
  EXPECT_EQ(app(p::od::kProducerHeartbeatTime), p::OdApp::ProducerHeartbeat);
  EXPECT_EQ(app(p::od::kModeRequest), p::OdApp::ModeRequest);
  EXPECT_EQ(app(p::od::kCurrentMode), p::OdApp::CurrentMode);
  EXPECT_EQ(app(p::od::kTimeSet), p::OdApp::TimeSet);
  EXPECT_EQ(app(p::od::kTleUpload), p::OdApp::TleUpload);
  EXPECT_EQ(app(p::od::kTleActive), p::OdApp::TleActive);
  EXPECT_EQ(app(p::od::kTleEpoch), p::OdApp::TleEpoch);
  EXPECT_EQ(app(p::od::kErrorRegister), p::OdApp::ErrorRegister);
  EXPECT_EQ(app({p::od::kErrorHistory, 0}), p::OdApp::ErrorCount);
  EXPECT_EQ(app({p::od::kFaultCounters, 1}), p::OdApp::FaultCounter);
}
}  // namespace
