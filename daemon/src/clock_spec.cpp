#include "adcs/daemon/clock_spec.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace adcs::daemon {

tl::expected<ClockSpec, std::string> parseClockSpec(std::string_view text) {
  if (text == "realtime") return ClockSpec{PacingKind::Realtime, 1.0};
  if (text == "lockstep") return ClockSpec{PacingKind::Lockstep, 1.0};
  constexpr std::string_view kScaled = "scaled:";
  if (text.substr(0, kScaled.size()) == kScaled) {
    const std::string_view number = text.substr(kScaled.size());
    double k = 0.0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), k);
    if (ec != std::errc{} || end != number.data() + number.size() || !std::isfinite(k) || k <= 0.0) {
      return tl::make_unexpected(
          fmt::format("bad clock '{}': the factor after 'scaled:' must be a number > 0", text));
    }
    return ClockSpec{PacingKind::Scaled, k};
  }
  return tl::make_unexpected(fmt::format("bad clock '{}': expected realtime, scaled:K or lockstep", text));
}

std::string toString(const ClockSpec& spec) {
  switch (spec.kind) {
    case PacingKind::Realtime: return "realtime";
    case PacingKind::Lockstep: return "lockstep";
    case PacingKind::Scaled: return fmt::format("scaled:{}", spec.scale);
  }
  return "?";
}

}  // namespace adcs::daemon
