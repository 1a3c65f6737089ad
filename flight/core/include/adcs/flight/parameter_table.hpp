#pragma once
// Stable parameter IDs for the object dictionary (the codec engineer maps them to OD indices).
// Rules: an ID is never reused or renumbered; new parameters get new IDs (additive only).
// ID layout: 0xGGNN, GG = group (01 mode, 02 sensor, 03 ephemeris, 04 detumble, 05 estimator,
// 06 control, 07 actuator, 08 guidance, 09 time), NN = entry. Vector fields take three IDs x, y, z.
#include <cstdint>
#include <span>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

enum class ParamKind : std::uint8_t { Real = 0, Integer = 1, Boolean = 2 };

struct ParamInfo {
  std::uint16_t id;
  std::string_view name;  // "group.field[.axis]"
  std::string_view unit;  // SI unit or "-" / "enum"
  ParamKind kind;
  double min;
  double max;
  double (*get)(const FlightParameters&) noexcept;
  void (*set)(FlightParameters&, double) noexcept;
};

/// The whole table, ordered by ID.
std::span<const ParamInfo> parameterTable() noexcept;

/// Entry of an ID or name; nullptr when unknown.
const ParamInfo* findParameter(std::uint16_t id) noexcept;
const ParamInfo* findParameter(std::string_view name) noexcept;

/// Read a parameter as a double (enums and bools as 0/1/2...).
tl::expected<double, ParamError> getParameter(const FlightParameters& p, std::uint16_t id) noexcept;

/// Range- and kind-check one value and write it into p (p unchanged on error). Cross-field rules
/// are checked by validate(); FlightCore::setParameter runs both before applying.
tl::expected<void, ParamError> setParameter(FlightParameters& p, std::uint16_t id, double value) noexcept;
tl::expected<void, ParamError> setParameter(FlightParameters& p, std::string_view name, double value) noexcept;

}  // namespace adcs::flight
