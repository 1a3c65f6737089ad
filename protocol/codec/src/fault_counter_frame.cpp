// The 0x1D0 frame from TPDO5's mapping and the table's bindings (fault_counter_frame.hpp).
#include "adcs/protocol/fault_counter_frame.hpp"

#include <algorithm>
#include <vector>

#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/messages.hpp"
#include "adcs/protocol/pdo_map.hpp"

namespace adcs::protocol {
namespace {

struct Field {
  PdoMappingEntry where;
  OdApp app = OdApp::None;
  std::size_t slot = 0;
};
struct Layout {
  std::uint32_t cobId = 0;
  std::uint8_t dlc = 0;
  std::vector<Field> fields;
};

// The TPDO whose mapped objects are bound to the fault counters (TPDO5 in the ICD).
Layout findLayout() {
  const auto od = adcsObjectDictionary();
  for (const auto& l : pdoLayouts(od)) {
    if (!l.transmit) continue;
    Layout out{l.cobId, static_cast<std::uint8_t>((l.totalBits() + 7) / 8), {}};
    bool counters = false;
    for (const auto& m : l.entries) {
      const OdEntry* e = findOdEntry(od, m.object);
      const OdApp app = e != nullptr ? e->app : OdApp::None;
      counters = counters || app == OdApp::FaultCounter;
      out.fields.push_back({m, app, e != nullptr ? e->slot : 0u});
    }
    if (counters) return out;
  }
  return Layout{cob::kAdcsFaultCounters, 8, {}};  // no bound TPDO: an all-zero frame (the tests fail first)
}

}  // namespace

CanFrame encodeAdcsFaultCounters(const AdcsFaultCounts& counts, std::uint8_t syncCounter) {
  static const Layout kLayout = findLayout();
  CanFrame f;
  f.id = kLayout.cobId;
  f.dlc = kLayout.dlc;
  for (const auto& x : kLayout.fields) {
    std::uint64_t v = 0;
    if (x.app == OdApp::FaultCounter && x.slot < counts.size()) v = counts[x.slot];
    if (x.app == OdApp::CycleSyncCounter) v = std::clamp<std::uint8_t>(syncCounter, 1, kSyncCounterMax);
    pdoFieldStore(x.where, v, std::span(f.data.data(), f.dlc));
  }
  return f;
}

}  // namespace adcs::protocol
