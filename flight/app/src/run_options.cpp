#include "adcs/fsw/run_options.hpp"

#include <cstdint>

namespace adcs::fsw {

ExecutiveOptions executiveOptions(const daemon::BusTable& bus, bool lockstep, double scale) {
  ExecutiveOptions eo;
  eo.lockstep = lockstep;
  if (!lockstep) eo.scale = scale;
  eo.sensorDeadline_ns = static_cast<std::int64_t>(bus.sensorDeadline_s * 1e9);
  eo.syncLossPeriods = bus.syncLossPeriods;
  eo.syncStandbyPeriods = bus.syncStandbyPeriods;
  eo.lockstepDeadline_ns = static_cast<std::int64_t>(bus.lockstepSensorDeadline_s * 1e9);
  eo.lockstepSyncLoss_ns = static_cast<std::int64_t>(bus.lockstepSyncLoss_s * 1e9);
  eo.heartbeatTimeout_ns = static_cast<std::int64_t>(bus.heartbeatTimeout_s * 1e9);
  return eo;
}

}  // namespace adcs::fsw
