// PDO layouts from the OD's CiA 301 communication and mapping parameters (adcs/protocol/pdo_map.hpp).
#include "adcs/protocol/pdo_map.hpp"

namespace adcs::protocol {
namespace {
constexpr std::uint16_t kRpdoComm = 0x1400, kRpdoMap = 0x1600, kTpdoComm = 0x1800, kTpdoMap = 0x1A00;
constexpr std::uint16_t kPdoParamCount = 0x200;  // 512 PDOs of each direction (CiA 301)

std::optional<std::int64_t> value(std::span<const OdEntry> od, std::uint16_t index, std::uint8_t sub) {
  const OdEntry* e = findOdEntry(od, {index, sub});
  if (e == nullptr || e->access != OdAccess::Const) return std::nullopt;  // static parameters only
  return e->minRaw;
}

std::optional<PdoLayout> layout(std::span<const OdEntry> od, bool transmit, std::uint16_t offset) {
  const std::uint16_t comm = static_cast<std::uint16_t>((transmit ? kTpdoComm : kRpdoComm) + offset);
  const std::uint16_t map = static_cast<std::uint16_t>((transmit ? kTpdoMap : kRpdoMap) + offset);
  const auto cob = value(od, comm, 1);
  const auto count = value(od, map, 0);
  if (!cob || !count) return std::nullopt;
  PdoLayout l;
  l.transmit = transmit;
  l.number = static_cast<std::uint16_t>(offset + 1);
  l.cobId = static_cast<std::uint16_t>(*cob & 0x7FF);
  l.transmissionType = static_cast<std::uint8_t>(value(od, comm, 2).value_or(0));
  std::size_t bit = 0;
  for (std::int64_t k = 1; k <= *count; ++k) {
    const auto m = value(od, map, static_cast<std::uint8_t>(k));
    if (!m) return std::nullopt;  // a missing entry: no usable layout
    const auto u = static_cast<std::uint32_t>(*m);
    PdoMappingEntry e{{static_cast<std::uint16_t>(u >> 16), static_cast<std::uint8_t>((u >> 8) & 0xFF)}, bit, u & 0xFF};
    bit += e.bitLength;
    l.entries.push_back(e);
  }
  return l;
}
}  // namespace

std::size_t PdoLayout::totalBits() const {
  std::size_t n = 0;
  for (const auto& e : entries) n += e.bitLength;
  return n;
}

std::vector<PdoLayout> pdoLayouts(std::span<const OdEntry> od) {
  std::vector<PdoLayout> out;
  for (bool transmit : {false, true}) {
    for (std::uint16_t i = 0; i < kPdoParamCount; ++i) {
      const std::uint16_t comm = static_cast<std::uint16_t>((transmit ? kTpdoComm : kRpdoComm) + i);
      if (!odIndexExists(od, comm)) continue;
      if (auto l = layout(od, transmit, i)) out.push_back(std::move(*l));
    }
  }
  return out;
}

std::optional<PdoFieldLocation> locatePdoField(std::span<const OdEntry> od, SdoAddress object) {
  for (const auto& l : pdoLayouts(od)) {
    for (const auto& e : l.entries) {
      if (e.object == object) return PdoFieldLocation{l.cobId, e};
    }
  }
  return std::nullopt;
}

std::optional<std::int64_t> pdoFieldRaw(const PdoMappingEntry& e, bool isSigned, std::span<const std::uint8_t> payload) {
  if (e.bitLength == 0 || e.bitLength > 64 || e.bitOffset + e.bitLength > payload.size() * 8) return std::nullopt;
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < e.bitLength; ++i) {
    const std::size_t b = e.bitOffset + i;
    u |= static_cast<std::uint64_t>((payload[b / 8] >> (b % 8)) & 1u) << i;
  }
  if (isSigned && e.bitLength < 64 && ((u >> (e.bitLength - 1)) & 1u) != 0) u |= ~std::uint64_t{0} << e.bitLength;
  return static_cast<std::int64_t>(u);
}

bool pdoFieldStore(const PdoMappingEntry& e, std::uint64_t raw, std::span<std::uint8_t> payload) {
  if (e.bitLength == 0 || e.bitLength > 64 || e.bitOffset + e.bitLength > payload.size() * 8) return false;
  for (std::size_t i = 0; i < e.bitLength; ++i) {
    const std::size_t b = e.bitOffset + i;
    const auto bit = static_cast<std::uint8_t>(1u << (b % 8));
    if (((raw >> i) & 1u) != 0) {
      payload[b / 8] = static_cast<std::uint8_t>(payload[b / 8] | bit);
    } else {
      payload[b / 8] = static_cast<std::uint8_t>(payload[b / 8] & ~bit);
    }
  }
  return true;
}

}  // namespace adcs::protocol
