#pragma once
// Physical values of a decoded message as flat JSON, keyed by the signal names of protocol/icd/adcs.dbc
// (tests/protocol/dbc_check.py compares the two).
#include <string>

#include "adcs/protocol/codec.hpp"

namespace adcs::protocol::tools {

// {"name":"Magnetometer","signals":{"MagX":...}} (without the surrounding braces of the line).
std::string messageJson(const Message& m);
std::string jsonEscape(std::string_view s);

}  // namespace adcs::protocol::tools
