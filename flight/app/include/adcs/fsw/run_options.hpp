#pragma once
// The executive's options from a run's [bus] table. adcs_run_config's BusTable is the one place for
// the defaults and bounds of every [bus] value (issue 13 item 2); ExecutiveOptions carries none of its
// own, so adcs-fsw, the in-process closed loops and the tests all start from BusTable{} or the
// scenario's table. A separate library (adcs_fsw_run_options) so the executive itself keeps no
// dependency on the daemon's configuration code (docs/architecture.md).
#include "adcs/daemon/run_config.hpp"
#include "adcs/fsw/executive.hpp"

namespace adcs::fsw {

// lockstep: lock-step semantics (the relaxed watchdog and deadline); scale: a scaled:K clock's K
// (periods are period/K of wall time), ignored in lock-step.
[[nodiscard]] ExecutiveOptions executiveOptions(const daemon::BusTable& bus, bool lockstep, double scale = 1.0);

}  // namespace adcs::fsw
