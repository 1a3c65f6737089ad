#pragma once
// The plant's own faults (scenario [[faults.sensor]] / [[faults.actuator]], docs/plant.md) as events in
// sim time, so a run directory shows when each one was active (issue 8: "each fault is recorded with
// its time in the run directory"). Bus faults are recorded by the FaultyBus decorator (faults-*.csv);
// this covers what the plant does to its sensors and coils. Pure bookkeeping: the caller feeds the
// cycle times in (PlantSession::openCycle) and writes the CSV (adcs-plantd, RUN_DIR/faults-plant.csv).
//
// A sensor fault is active for start_s <= t < end_s at the sample time t of a cycle (the plant samples
// at the cycle start), so the "start" event is the first cycle whose frames carry it and "end" the
// first cycle whose frames no longer do. Actuator faults act inside the integration; their events carry
// the cycle in which the window opens / closes, the exact window is in the row.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "adcs/plant/config.hpp"

namespace adcs::daemon {

struct PlantFaultEvent {
  double t_s = 0.0;          // sim time of the cycle
  std::uint64_t cycle = 0;
  bool start = true;         // false: end
  std::string target;        // magnetometer, gyroscope, sun_sensor, sun_sensor[2], temperature, gnss, battery, coil0..
  std::string kind;          // off stuck offset spike noise_scale intermittent | stuck open
  double windowStart_s = 0.0;
  double windowEnd_s = 0.0;  // +inf printed as "inf"
  std::string parameters;    // e.g. "value=1e-05;0;0", "probability=0.3", "stuck_duty=0.5"
};

class PlantFaultLog {
 public:
  explicit PlantFaultLog(const plant::PlantConfig& config);
  // Cycle `cycle` opens at sim time t_s: records the transitions since the previous call.
  void onCycle(std::uint64_t cycle, double t_s);
  bool anyConfigured() const { return !entries_.empty(); }
  const std::vector<PlantFaultEvent>& events() const { return events_; }
  // CSV header "t_s,cycle,event,target,kind,window_start_s,window_end_s,parameters" and one row per event.
  void writeCsv(std::ostream& out) const;

 private:
  struct Entry {
    PlantFaultEvent proto;
    bool active = false;
  };
  std::vector<Entry> entries_;
  std::vector<PlantFaultEvent> events_;
};

std::string toString(plant::SensorId s);
std::string toString(plant::SensorFaultKind k);
std::string toString(plant::ActuatorFaultKind k);

}  // namespace adcs::daemon
