#pragma once
// The ADCS fault-counter frame (0x1D0, TPDO5; docs/icd.md "0x1D0 AdcsFaultCounters") packed from the
// one OD table: TPDO5's mapping parameter says where each mapped object sits, and each mapped object's
// binding (OdApp::FaultCounter + slot, OdApp::CycleSyncCounter) says which value it carries. The OD
// read of 0x2210 and the stats file name the same counters through the same bindings, so a counter
// added to the table shows up in all three; test_protocol_pdo_map checks the frame against the codec.
#include <cstdint>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/object_dictionary.hpp"

namespace adcs::protocol {

// counts: the 32-bit counters (OD 0x2210); the frame carries each one's low bits (modulo 256), and
// syncCounter (clamped into 1..240, as every encoder of the codec does) in the CycleSyncCounter field.
CanFrame encodeAdcsFaultCounters(const AdcsFaultCounts& counts, std::uint8_t syncCounter);

}  // namespace adcs::protocol
