#pragma once
// Pipeline stage "time" (docs/flight.md "The cycle as a pipeline"): this cycle's instant on the
// continuous timeline, its split UTC Julian date and dt since the previous cycle. A step that is not
// positive, longer than time.maxGapPeriods control periods plus time.maxGapMargin, or a clock set by
// the OBC is a jump: dt falls back to the control period and the stages that difference successive
// cycles (B-dot, guidance rate, LQR plan, ephemeris interpolation) restart.
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct CycleTime {
  double t_s{0.0};            // timeline seconds (timelineSeconds) of this cycle
  double jdUtcDay{0.0};       // this cycle's UTC Julian date, split: the epoch's day (ends in .5) ...
  double jdUtcFraction{0.0};  // ... and the fraction, which may run past 1 (astro normalises it)
  double dt_s{0.1};           // since the previous cycle; the control period on the first cycle and a jump
  bool jumped{false};         // a jump after the first cycle (counted as faults.timeJumps)
};

class CycleClock {
 public:
  /// The time of this cycle; timeSet: the OBC set the clock this cycle (always a jump).
  CycleTime advance(const MissionTime& time, bool timeSet, double controlPeriod_s, const TimeParameters& p) noexcept;
  void reset() noexcept { haveTime_ = false; }

 private:
  bool haveTime_{false};
  double lastTime_s_{0.0};
};

}  // namespace adcs::flight
