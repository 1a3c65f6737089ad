#pragma once
// The check functions of the rule table (rules.cpp). Each is a pure function of the Trace.
#include "adcs/bench/conformance/rules.hpp"

namespace adcs::bench::conformance::checks {

// both targets (checks_common.cpp)
CheckResult idsAndDlc(const Trace&, const Rule&);
CheckResult valueRanges(const Trace&, const Rule&);
CheckResult heartbeatPeriod(const Trace&, const Rule&);
CheckResult bootUp(const Trace&, const Rule&);
CheckResult pdosOnlyOperational(const Trace&, const Rule&);
CheckResult heartbeatState(const Trace&, const Rule&);
CheckResult malformedIgnored(const Trace&, const Rule&);
CheckResult nmtAddressing(const Trace&, const Rule&);
CheckResult emcyFormat(const Trace&, const Rule&);
// heartbeat producer (checks_heartbeat.cpp)
CheckResult heartbeatPreOperational(const Trace&, const Rule&);  // both
CheckResult heartbeatStopped(const Trace&, const Rule&);         // both
CheckResult heartbeatWithoutSync(const Trace&, const Rule&);     // adcs-fsw
CheckResult heartbeatPeriodChange(const Trace&, const Rule&);    // adcs-fsw
// adcs-fsw (checks_fsw.cpp)
CheckResult syncEcho(const Trace&, const Rule&);
CheckResult telemetryCycle(const Trace&, const Rule&);
CheckResult responseDeadline(const Trace&, const Rule&);
CheckResult telemetryPeriods(const Trace&, const Rule&);
CheckResult emcySyncLoss(const Trace&, const Rule&);
CheckResult emcyHeartbeatLoss(const Trace&, const Rule&);
CheckResult sdoProbes(const Trace&, const Rule&);  // every probe recorded for the rule meets its expectation
// adcs-plantd (checks_plant.cpp)
CheckResult syncSequence(const Trace&, const Rule&);
CheckResult syncPeriod(const Trace&, const Rule&);
CheckResult timeOfDay(const Trace&, const Rule&);
CheckResult sensorPdos(const Trace&, const Rule&);
CheckResult slowPdos(const Trace&, const Rule&);
CheckResult nmtStartAfterBootUp(const Trace&, const Rule&);
CheckResult mtqCommandTimeout(const Trace&, const Rule&);

}  // namespace adcs::bench::conformance::checks
