#pragma once
// What the fault-injecting bus decorator does (issue 8, "Fault injection"; docs/reliability.md): a list
// of rules, each one fault kind applied to the frames it matches (by COB-ID and/or by node), in one
// direction (what the wrapped node sends, what it receives, or both), inside an active time window.
// Seeded: every random draw comes from one stream per rule derived from the plan's seed, so the same
// frame sequence and seed give the same faults, whatever the pacing.
//
// Two ways to write a plan, both parsed here with errors that name the bad key:
//  - TOML (a scenario table, e.g. top-level [bus_faults]):
//        [bus_faults]
//        seed = 7
//        time_base = "sync"          # "sync" (default): SYNC frames seen x period; "clock": the clock
//        period_s = 0.1              # control period used by time_base = "sync"
//        [[bus_faults.rule]]
//        kind = "drop"               # drop|delay|duplicate|reorder|corrupt|wrong_dlc|babble|silent|error_frame
//        direction = "receive"       # send|receive|both (default both)
//        ids = [0x191, "0x291"]      # match these COB-IDs (default: every frame) ...
//        node = "bmx160"             # ... and/or this node (name or 1..0x3F; COB-ID & 0x3F)
//        start_s = 10.0              # active for start_s <= t < end_s
//        end_s = 70.0
//        probability = 0.1           # per matching frame (drop, duplicate, reorder, corrupt, wrong_dlc, error_frame)
//        burst = 3                   # drop: a triggered drop removes this many consecutive matching frames
//        delay_s = 0.02              # delay: hold time ...
//        jitter_s = 0.01             # ... plus uniform [-jitter, +jitter], never below 0
//        dlc = 5                     # wrong_dlc: the DLC sent (default: random 0..15 other than the true one)
//        bits = 1                    # corrupt: data bits flipped
//        babble_id = 0x7F0           # babble: identifier, DLC, rate of the flood
//        babble_dlc = 8
//        rate_Hz = 8000.0            # default 8000/s: a 1 Mbit/s bus full of 8-byte frames
//  - Command line, one rule per spec "KIND[:key=value,key=value...]" with the same keys; ids are joined
//    with '+': "drop:probability=0.1,ids=0x191+0x291,direction=receive", "silent:node=bmx160,start_s=10,end_s=70".
//    Plan-level keys in a spec list: "seed=N", "time_base=sync|clock", "period_s=X".
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>
#include <toml++/toml.h>

#include "adcs/protocol/can_frame.hpp"


namespace adcs::protocol::faults {

enum class FaultKind : std::uint8_t {
  Drop,        // frame lost (random rate, optional bursts)
  Delay,       // frame held for delay +- jitter
  Duplicate,   // frame passed twice
  Reorder,     // frame held back and passed after the next frame in the same direction
  Corrupt,     // `bits` data bits flipped (an identifier bit when DLC is 0)
  WrongDlc,    // DLC replaced (payload bytes kept)
  Babble,      // a node flooding the bus: frames injected at rate_Hz while active (matches nothing)
  Silent,      // every matching frame dropped while active: a node going silent and coming back
  ErrorFrame,  // an error frame injected (receive side) before the matching frame
};
inline constexpr std::size_t kFaultKindCount = 9;
std::string_view toString(FaultKind k);

enum class Direction : std::uint8_t { Send, Receive, Both };
std::string_view toString(Direction d);

struct FrameMatch {
  std::vector<std::uint32_t> ids;  // empty: any identifier
  std::uint8_t node = 0;           // 0: any node; else COB-ID & 0x3F must equal it (NMT/SYNC/TIME have none)
  bool matches(const CanFrame& f) const;
};

struct FaultRule {
  FaultKind kind = FaultKind::Drop;
  Direction direction = Direction::Both;
  FrameMatch match;
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
  double probability = 1.0;
  int burst = 1;
  double delay_s = 0.0;
  double jitter_s = 0.0;
  std::optional<std::uint8_t> dlc;
  int bits = 1;
  std::uint32_t babbleId = 0x7F0;  // not a COB-ID of the ICD: the receivers count it as unknown
  std::uint8_t babbleDlc = 8;
  double rate_Hz = 8000.0;
  std::string text;  // the rule as written (for logs)
};

enum class TimeBase : std::uint8_t {
  Sync,   // t = SYNC frames seen by the decorator (before any fault) x period: bus time, deterministic
  Clock,  // t = the decorator's clock (default: wall time since it was created)
};

struct FaultPlan {
  std::uint64_t seed = 1;
  TimeBase timeBase = TimeBase::Sync;
  double period_s = 0.1;  // JNANAM "Sampling frequency": 10 Hz control cycle
  std::vector<FaultRule> rules;
  bool empty() const { return rules.empty(); }
};

// One line: "<where>: <key>: <reason>", e.g. "bus_faults.rule[2]: probabilty: unknown key".
struct FaultConfigError {
  std::string message;
};

// The TOML table (e.g. root["bus_faults"]); `where` prefixes the keys in errors.
tl::expected<FaultPlan, FaultConfigError> parseFaultPlanToml(const toml::table& table, std::string_view where = "bus_faults");
// One command-line rule spec; `where` names the option in errors ("--fault").
tl::expected<FaultRule, FaultConfigError> parseFaultSpec(std::string_view spec, std::string_view where = "--fault");
// Appends specs to a plan: plan-level "seed=", "time_base=", "period_s=" items or rules.
tl::expected<void, FaultConfigError> applyFaultSpecs(FaultPlan& plan, const std::vector<std::string>& specs,
                                                     std::string_view where = "--fault");
// Checks ranges and kind/key consistency (also called by the parsers).
tl::expected<void, FaultConfigError> validate(const FaultRule& rule, std::string_view where);

}  // namespace adcs::protocol::faults
