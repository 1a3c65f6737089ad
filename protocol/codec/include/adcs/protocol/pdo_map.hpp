#pragma once
// Reading the CiA 301 PDO parameters of an object dictionary (docs/icd.md "PDO communication and
// mapping"): where a mapped object sits in which PDO, and its raw value in a frame's payload. The
// mapping entries of the OD table are the one description; the flight app serves the mapped objects
// (0x2400..0x24FF) from the last frame through these functions, and the tests check them against the DBC.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "adcs/protocol/object_dictionary.hpp"

namespace adcs::protocol {

// One mapping entry (CiA 301 7.5.2.36): index << 16 | subindex << 8 | length in bits.
struct PdoMappingEntry {
  SdoAddress object;
  std::size_t bitOffset = 0;  // from bit 0 of the payload (entries are packed from sub 1 on)
  std::size_t bitLength = 0;
};

struct PdoLayout {
  bool transmit = false;        // TPDO (0x1800/0x1A00) or RPDO (0x1400/0x1600)
  std::uint16_t number = 0;     // 1-based PDO number
  std::uint16_t cobId = 0;      // 11-bit COB-ID from the communication parameter sub 1
  std::uint8_t transmissionType = 0;
  std::vector<PdoMappingEntry> entries;
  std::size_t totalBits() const;
};

// Every PDO with a communication and a mapping parameter in `od`, RPDOs first, by number.
std::vector<PdoLayout> pdoLayouts(std::span<const OdEntry> od);
// The PDO and mapping entry that carry `object`, if mapped.
struct PdoFieldLocation {
  std::uint16_t cobId = 0;
  PdoMappingEntry entry;
};
std::optional<PdoFieldLocation> locatePdoField(std::span<const OdEntry> od, SdoAddress object);
// The field's raw value in `payload` (little-endian bit order, CiA 301); sign-extended when `isSigned`.
// nullopt when the payload is shorter than the field's end.
std::optional<std::int64_t> pdoFieldRaw(const PdoMappingEntry& e, bool isSigned, std::span<const std::uint8_t> payload);
// The inverse: writes the low bitLength bits of `raw` at the field's place; false (payload untouched)
// when the payload is shorter than the field's end.
bool pdoFieldStore(const PdoMappingEntry& e, std::uint64_t raw, std::span<std::uint8_t> payload);

}  // namespace adcs::protocol
