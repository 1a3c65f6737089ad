#pragma once
// Passive mode of the conformance suite (`adcs-bench conformance --log bus.log --target fsw|plant`): a
// recorded candump -L trace (as `adcs-bench run` leaves in RUN_DIR/bus.log) turned into a Trace that the
// same rule checks judge (rules.hpp). Nothing is sent; the rules that need the suite's stimuli are SKIPped
// (Passive::Live), the timing rules too unless the log's clock is real time (Passive::RealTime).
//
// Who sent a frame: a recording of a run holds two parties, the flight software (ADCS node 0x10) and the
// plant (OBC and the sensor/driver nodes). A frame is the fsw's when its COB-ID is one the ICD gives the
// ADCS (docs/icd.md "COB-ID map") or, for an ID the map does not know, when its low 7 bits are node ID 0x10;
// every other frame is the plant's (error frames are nobody's). The target's frames are judged, the
// other party's are what the target answers.
//
// Marks derived from the traffic, so that the checks' phase windows mean the same as in a live run:
//   begin / end          first frame / just after the last one
//   fsw:   nmt.start = op.begin  the first NMT start for node 0 or 0x10 (else the first 0x213, a log that
//                                starts with the ADCS already Operational); op.end = the next NMT command to
//                                the ADCS that leaves Operational, else end (the first Operational span)
//   plant: op.begin = begin, op.end = nodes.stop = end
//   adcs.bootup / adcs.restart   the first / second 0x710 boot-up (for ICD-045), 1 ns before the frame:
//                                in a lock-step log the OBC's NMT start carries the same timestamp
#include <optional>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/bench/conformance/trace.hpp"

namespace adcs::bench::conformance {

struct LogTraceOptions {
  Target target = Target::Fsw;
  CheckOptions checks;
  // --clock; when not given, the clock of the run directory the log lies in (clockOfRunDirectory).
  std::optional<LogClock> clock;
};

// Frames counted while reading (also in Trace::values as "log.frames", "log.target", "log.unknown_id",
// "log.malformed", "log.undecodable"): unknown = a standard data frame whose COB-ID is in no node's map;
// malformed = an RTR, 29-bit or error frame, or a known COB-ID with another DLC; undecodable = the right
// DLC but the codec rejects the payload (reserved value, range, enum).
struct LogCounts {
  std::int64_t frames = 0, target = 0, unknownId = 0, malformed = 0, undecodable = 0;
};

// `name` is used in error messages ("bus.log:17: ..."). Errors: an empty log, a line that is not a
// candump -L line (with its number; a truncated last line included), a line without a timestamp.
tl::expected<Trace, std::string> traceFromLogText(std::string_view text, const std::string& name, const LogTraceOptions& o);
// Reads the file; the clock is o.clock, else clockOfRunDirectory(the log's folder), else Unknown.
tl::expected<Trace, std::string> traceFromLogFile(const std::string& path, const LogTraceOptions& o);

// The clock of an `adcs-bench run` directory: metrics.json's "clock" member ("lockstep" / "realtime"),
// written by the harness at the end of every run; nullopt when there is no metrics.json or it names
// neither. `source` receives a description for the report.
std::optional<LogClock> clockOfRunDirectory(const std::string& dir, std::string* source = nullptr);

LogCounts logCounts(const Trace& t);
std::string formatLogSummary(const Trace& t);  // one line: frames, the target's, unknown, malformed, clock

}  // namespace adcs::bench::conformance
