#pragma once
// Helpers shared by the rule checks: frame selection by producer, time windows between marks, SYNC cycles.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adcs/bench/conformance/rules.hpp"
#include "adcs/protocol/codec.hpp"

namespace adcs::bench::conformance::detail {

inline constexpr std::int64_t kFar = INT64_MAX / 4;

struct Window {
  std::int64_t begin = 0;
  std::int64_t end = kFar;
  bool contains(std::int64_t t) const { return t >= begin && t < end; }
};

// [mark a, mark b); nullopt when a mark is missing (the driver did not get that far).
std::optional<Window> window(const Trace& tr, std::string_view a, std::string_view b);

bool isStandardData(const protocol::CanFrame& f);
bool isTarget(const TraceFrame& f);
// The target's frames with this COB-ID (standard data frames only).
std::vector<const TraceFrame*> targetFrames(const Trace& tr, std::uint32_t id);
// Whether a well-formed frame with this ID decodes.
std::optional<protocol::Message> decodeOk(const TraceFrame& f);

// One SYNC cycle: the SYNC (sent by the tool when the target is the fsw, received when it is the plant)
// and the target's frames until the next SYNC.
struct Cycle {
  std::int64_t t_ns = 0;
  std::uint8_t counter = 0;
  std::vector<const TraceFrame*> frames;  // every other frame until the next SYNC of that side, in order
  std::int64_t end_ns = kFar;
};
// Cycles opened by SYNCs from the tool (fromTool = true) or from the target (false), all of them.
std::vector<Cycle> cycles(const Trace& tr, bool syncFromTool);
// The cycles whose SYNC lies in w.
std::vector<const Cycle*> cyclesIn(const std::vector<Cycle>& all, const Window& w);

inline std::int64_t absNs(std::int64_t v) { return v < 0 ? -v : v; }
std::string hex3(std::uint32_t id);
std::string ms(std::int64_t ns);  // "12.3 ms"
CheckResult pass(std::string detail);
CheckResult fail(std::string detail);
CheckResult skip(std::string detail);  // not judged (passive mode: nothing of the kind in the log)

// The COB-IDs each target produces (docs/icd.md "COB-ID map") and its heartbeats.
bool producedBy(Target t, std::uint32_t id);
std::vector<std::uint32_t> heartbeatIds(Target t);

}  // namespace adcs::bench::conformance::detail
