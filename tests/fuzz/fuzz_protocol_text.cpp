// libFuzzer target over the text parsers: candump -L / ID#HEX lines and the TLE validator.
// Invariant: a parsed frame formats to text that parses back to the same frame.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/tle_validator.hpp"
#include "fuzz_common.hpp"

using namespace adcs::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto p = parseFrameText(text)) {
    const auto again = parseFrameText(formatFrameText(p->frame));
    ADCS_FUZZ_CHECK(again.has_value());
    CanFrame a = p->frame;
    CanFrame b = again->frame;
    ADCS_FUZZ_CHECK(a == b);
    (void)decode(a);
  }
  if (auto t = validateTlePair(text)) {
    ADCS_FUZZ_CHECK(t->line1.size() == 69 && t->line2.size() == 69);
    ADCS_FUZZ_CHECK(tleChecksum(t->line1) == t->line1[68] - '0');
  }
  (void)validateTleLine(text, 1);
  (void)validateTleLine(text, 2);
  (void)tleChecksum(text);
  return 0;
}
