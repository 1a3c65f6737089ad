#pragma once
// Small host facilities shared by the harness, the attach recorder and the campaign pool: wall clock,
// run-directory time stamps, the running executable, the UDP port-block probe of the fallback bus, and
// the ADCS mode names of the progress lines.
#include <cstdint>
#include <string>

namespace adcs::bench {

/// CLOCK_MONOTONIC in seconds (wall time of a run; never the simulated time).
double monotonic_s();
/// UTC now as 20261213T150102Z, for default run-directory names.
std::string utcStamp();
/// Path of the running executable (/proc/self/exe), or `fallback` when it cannot be read.
std::string selfExecutable(const std::string& fallback);
/// True when all 16 ports of the UDP loopback block starting at `base` can be bound (docs/transports.md).
bool udpBlockFree(std::uint16_t base);
/// Name of an ADCS mode code as reported on the bus (ICD 0x490 mode byte), "-" when unknown, for the
/// progress lines of run and run --attach.
const char* adcsModeName(int code);

}  // namespace adcs::bench
