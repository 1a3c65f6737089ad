#include "adcs/flight/cycle_time.hpp"

#include "adcs/flight/ephemeris.hpp"

namespace adcs::flight {

CycleTime CycleClock::advance(const MissionTime& time, bool timeSet, double controlPeriod_s,
                              const TimeParameters& p) noexcept {
  CycleTime c;
  const double sinceEpoch_s = static_cast<double>(time.sinceEpoch_ns) * 1e-9;
  c.t_s = timelineSeconds(time.epochJdUtcDay, time.epochJdUtcFraction) + sinceEpoch_s;
  c.jdUtcDay = time.epochJdUtcDay;
  c.jdUtcFraction = time.epochJdUtcFraction + sinceEpoch_s / 86400.0;
  c.dt_s = controlPeriod_s;
  if (haveTime_) {
    const double d = c.t_s - lastTime_s_;
    if (timeSet || !(d > 0.0) || d > p.maxGapPeriods * controlPeriod_s + p.maxGapMargin_s) {
      c.jumped = true;
    } else {
      c.dt_s = d;
    }
  }
  haveTime_ = true;
  lastTime_s_ = c.t_s;
  return c;
}

}  // namespace adcs::flight
