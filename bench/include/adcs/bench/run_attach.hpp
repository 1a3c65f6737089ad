#pragma once
// `adcs-bench run --attach SCENARIO --bus URI [--plant-run DIR | --truth PATH] [--out DIR]` (issue 6:
// "starts both processes (or attaches to running ones)"). Starts nothing: joins the bus as a silent
// listener, records every frame to OUT/bus.log (candump -L, receive timestamps), keeps OUT/progress
// (bus time = SYNCs seen x control period) and a progress line on a terminal, and stops
//   - on SIGINT/SIGTERM (the normal way to end an open-ended attach: exit 0, "stopped by signal"),
//   - when the plant's run ends: PLANT_RUN/plantd.json is written (the plant writes it at its end), or
//   - when the bus has been silent for --idle-timeout seconds after a SYNC (the plant ended or died).
// Then it copies the plant's truth.csv (and plantd.json / fsw.json when PLANT_RUN holds them) and the
// scenario into OUT and writes metrics.json exactly as `adcs-bench run` does (run_metrics.hpp), plus
// OUT/attach.json (frames, SYNCs, drops, why it stopped, whether the recording saw the run's start).
//
// The bus-timed metrics count SYNCs from the start of bus.log, so they line up with truth.csv only when
// the recording starts before the plant's first SYNC: attach first, then start the processes. A late
// attach is detected (no NMT start of the ADCS and a first SYNC counter != 1 before the first SYNC),
// reported in attach.json (from_start false) and on stderr.
#include "adcs/bench/run_harness.hpp"

namespace adcs::bench {

// Exit codes: 0 recorded and metrics written (or recording only, when no truth was given), 1 no SYNC
// within --wait or the metrics failed, 2 bad command line / scenario / bus.
int runAttached(const RunOptions& o);

}  // namespace adcs::bench
