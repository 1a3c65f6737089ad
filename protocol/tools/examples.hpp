#pragma once
// Example traffic for `adcs-icd encode`: one full schedule cycle of plausible values, or random valid
// messages of every type (for the DBC cross-check).
#include <cstdint>
#include <vector>

#include "adcs/protocol/codec.hpp"

namespace adcs::protocol::tools {

std::vector<CanFrame> exampleCycle();
std::vector<CanFrame> randomFrames(int count, std::uint64_t seed);

}  // namespace adcs::protocol::tools
