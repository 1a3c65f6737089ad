#pragma once
// The plant's pacing mode as given on the command line: `realtime`, `scaled:K` or `lockstep`
// (ARCHITECTURE.md "Time"). Parsing is a pure function so every program validates the same way.
#include <string>
#include <string_view>

#include <tl/expected.hpp>

namespace adcs::daemon {

enum class PacingKind { Realtime, Scaled, Lockstep };

struct ClockSpec {
  PacingKind kind = PacingKind::Lockstep;
  double scale = 1.0;  // wall periods per sim period is 1/scale; 1 for realtime, K for scaled:K, unused for lockstep

  friend bool operator==(const ClockSpec&, const ClockSpec&) = default;
};

// "realtime" | "scaled:K" (K a finite number > 0, e.g. scaled:10 or scaled:0.5) | "lockstep".
tl::expected<ClockSpec, std::string> parseClockSpec(std::string_view text);
std::string toString(const ClockSpec& spec);

}  // namespace adcs::daemon
