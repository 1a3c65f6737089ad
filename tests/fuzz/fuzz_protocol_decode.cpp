// libFuzzer target over every frame decoder (codec decode, SDO PDU decoders) and the multi-frame
// helpers fed with what decodes. Invariants: accepted frames are canonical (re-encoding reproduces
// id, DLC and payload), flagged frames are never accepted.
#include <cstddef>
#include <cstdint>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/sdo.hpp"
#include "adcs/protocol/sync_tracker.hpp"
#include "fuzz_common.hpp"

using namespace adcs::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SunSensorAssembler sun;
  GnssFixAssembler gnss;
  SyncTracker sync;
  for (std::size_t off = 0; off < size || off == 0; off += fuzz::kRecord) {
    const CanFrame f = fuzz::frameFrom(data + off, size > off ? size - off : 0);
    const auto m = decode(f);
    if (m) {
      ADCS_FUZZ_CHECK(!f.extended && !f.rtr && !f.error && f.id <= CanFrame::kMaxStandardId);
      const CanFrame again = encode(*m);
      ADCS_FUZZ_CHECK(again.id == f.id && again.dlc == f.dlc);
      for (std::size_t i = 0; i < f.dlc && i < 8; ++i) ADCS_FUZZ_CHECK(again.data[i] == f.data[i]);
      if (const auto* g = std::get_if<SunSensorGroup>(&*m)) (void)sun.add(*g);
      if (const auto* a = std::get_if<GnssAxisState>(&*m)) (void)gnss.add(*a);
      if (const auto* s = std::get_if<Sync>(&*m)) {
        const auto c = sync.onSync(s->counter);
        ADCS_FUZZ_CHECK(c.event != SyncEvent::Invalid);
      }
    } else {
      ADCS_FUZZ_CHECK(!toString(m.error().code).empty());
    }
    (void)checkFrameCounter(f.data[0], f.data[1]);
    // The SDO PDU decoders accept any 8 bytes: what decodes must re-encode to the same meaning.
    if (auto c = decodeSdoClientPdu(f.data)) {
      const auto again = decodeSdoClientPdu(encodeSdoClientPdu(*c));
      ADCS_FUZZ_CHECK(again && *again == *c);
    }
    if (auto s = decodeSdoServerPdu(f.data)) {
      const auto again = decodeSdoServerPdu(encodeSdoServerPdu(*s));
      ADCS_FUZZ_CHECK(again && *again == *s);
    }
    if (size <= off) break;
  }
  return 0;
}
