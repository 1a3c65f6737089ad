#pragma once
// Flight parameter files (config/flight/*.toml) and `--param name=value` overrides for adcs-fsw.
// Keys are the stable parameter names of flight/core's parameter table: "group.field[.axis]", written as
// TOML tables ([group], dotted keys for axes). Every key is checked against the table; the result is
// validated as a whole (flight::validate) before the flight software starts.
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/flight/parameters.hpp"

namespace adcs::fsw {

tl::expected<void, std::string> applyParameterFile(flight::FlightParameters& p, const std::string& path);
// "name=value" (value a number; true/false accepted for booleans).
tl::expected<void, std::string> applyParameterAssignment(flight::FlightParameters& p, std::string_view assignment);
// One parameter by name (e.g. a scenario's [flight] parameters); `where` prefixes an error.
tl::expected<void, std::string> applyParameterValue(flight::FlightParameters& p, const std::string& name, double value,
                                                    const std::string& where);
std::string describe(const flight::ParamError& e);

}  // namespace adcs::fsw
