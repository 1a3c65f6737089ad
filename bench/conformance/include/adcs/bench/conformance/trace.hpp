#pragma once
// What one conformance run observed: every frame on the bus (ours and the target's) with a CLOCK_REALTIME
// timestamp, named marks where the peer driver changed phase (NMT command sent, SYNC paused, ...), and
// the SDO probes with their outcome. The rule checks (rules.hpp) are pure functions of a Trace, so they
// are unit-tested on synthetic traces (tests/conformance) and the drivers only have to record.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::bench::conformance {

enum class Target : std::uint8_t { Fsw, Plant };
std::string_view toString(Target t);  // "fsw" / "plant"

// The clock a recorded bus.log was made with (passive mode, log_trace.hpp): in a lock-step run the
// timestamps are bus time written by the plant (every frame of a cycle at its SYNC's time), so nothing
// about real-time behaviour can be read from them.
enum class LogClock : std::uint8_t { Unknown, Lockstep, Realtime };
std::string_view toString(LogClock c);  // "unknown" / "lockstep" / "realtime"

struct TraceFrame {
  protocol::CanFrame frame;
  std::int64_t t_ns = 0;   // CLOCK_REALTIME (receive timestamp, or the send time for our own frames)
  bool fromTool = false;   // sent by the conformance peer (else received from the target)
};

struct Mark {
  std::string name;
  std::int64_t t_ns = 0;
};

// One SDO exchange the driver ran for a rule, and what came back.
enum class SdoOutcome : std::uint8_t { Completed, Aborted, NoAnswer };
struct SdoProbe {
  std::string rule;         // the rule it belongs to (ICD-0xx)
  std::string what;         // e.g. "write 0x2000:0 = 4 (modeRequest beyond 3)"
  SdoOutcome outcome = SdoOutcome::NoAnswer;
  std::uint32_t abortCode = 0;           // when Aborted
  std::vector<std::uint8_t> data;        // upload: the bytes received
  // Expectation: an abort code, or completion with (for uploads) exactly these bytes, or no answer.
  std::optional<std::uint32_t> expectAbort;
  std::optional<std::vector<std::uint8_t>> expectData;
  std::optional<std::pair<std::int64_t, std::int64_t>> expectIntRange;  // little-endian signed value in [a, b]
  std::optional<std::pair<std::size_t, std::size_t>> expectSize;        // upload: bytes in [a, b]
  bool expectNoAnswer = false;
};

// Tolerances and expectations of the checks (the command line can relax them, e.g. in an emulated guest).
struct CheckOptions {
  std::int64_t period_ns = 100'000'000;            // ICD control period (JNANAM "Sampling frequency" 10 Hz)
  std::int64_t periodTolerance_ns = 30'000'000;    // one SYNC interval may deviate this much
  double meanPeriodTolerance = 0.02;               // the mean SYNC interval within 2 %
  int lateAllowance = 0;                           // SYNC intervals allowed beyond the tolerance (never > 3 periods)
  std::int64_t heartbeatPeriod_ns = 1'000'000'000; // OD 0x1017 default
  std::int64_t heartbeatTolerance_ns = 150'000'000;
  std::int64_t deadline_ns = 50'000'000;           // response deadline after SYNC (sensor deadline, docs/running.md)
  int syncLossPeriods = 5;                         // adcs-fsw --sync-loss-periods: magnetorquers off
  int syncStandbyPeriods = 5;                      // adcs-fsw --sync-standby-periods: EMCY (two-stage watchdog)
  std::int64_t emcyTolerance_ns = 200'000'000;     // allowance after the watchdog period
  std::int64_t heartbeatTimeout_ns = 3'000'000'000; // adcs-fsw --heartbeat-timeout (consumer time, bus time)
};

struct Trace {
  Target target = Target::Fsw;
  CheckOptions options;
  std::vector<TraceFrame> frames;
  std::vector<Mark> marks;
  std::vector<SdoProbe> probes;
  // Counters the driver read back (e.g. "canErrors.before"), by name.
  std::vector<std::pair<std::string, std::int64_t>> values;
  int badFramesSent = 0;
  std::string abortReason;  // non-empty when the driver could not complete its script (no target, ...)
  // Passive mode: the trace is a recorded bus.log, not a run of the suite's script. The marks are derived
  // from the traffic (log_trace.hpp); rules that need a stimulus are SKIPped, and the timing rules too
  // unless the log's clock is known to be real time.
  bool recorded = false;
  LogClock clock = LogClock::Unknown;
  std::string clockSource;  // how the clock was determined ("--clock", "metrics.json beside the log", ...)

  std::optional<std::int64_t> mark(std::string_view name) const;
  std::optional<std::int64_t> value(std::string_view name) const;
};

}  // namespace adcs::bench::conformance
