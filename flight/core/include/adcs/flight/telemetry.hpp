#pragma once
// Pipeline stage "telemetry" (docs/flight.md "The cycle as a pipeline"): CycleOutputs from the typed
// results of the stages before it, the diagnostics bits of this cycle, and the monotonic counters it
// owns (FaultCounters, the aid-source summaries). Nothing here feeds back into the next cycle.
#include "adcs/flight/attitude_determination.hpp"
#include "adcs/flight/control_stage.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/cycle_time.hpp"
#include "adcs/flight/ephemeris_stage.hpp"
#include "adcs/flight/guidance_stage.hpp"
#include "adcs/flight/mode_stage.hpp"
#include "adcs/flight/parameters.hpp"
#include "adcs/flight/sensor_stage.hpp"

namespace adcs::flight {

/// Everything one cycle produced, for the telemetry stage.
struct CycleResults {
  const CycleInputs& in;
  const CycleTime& time;
  const SensedState& sensed;
  const Environment& env;
  const ModeDecision& mode;
  const AttitudeEstimate& estimate;
  const PointingTarget& pointing;
  const ActuatorCommand& command;
  const CoilDrive& drive;
  bool outputsNonFinite;  // the NaN guard discarded the command this cycle
};

/// Add one cycle's update to a source's summary.
void accumulate(AidSourceSummary& summary, const AidSourceStatus& status) noexcept;

class Telemetry {
 public:
  const CycleOutputs& publish(const CycleResults& r, const FlightParameters& p) noexcept;
  [[nodiscard]] const CycleOutputs& outputs() const noexcept { return out_; }
  void reset() noexcept {
    out_ = CycleOutputs{};
    faults_ = FaultCounters{};
    magAidSummary_ = AidSourceSummary{};
    sunAidSummary_ = AidSourceSummary{};
  }

 private:
  std::uint32_t diagnostics(const CycleResults& r, const FlightParameters& p) const noexcept;
  void count(const CycleResults& r) noexcept;
  void fillEstimation(const CycleResults& r) noexcept;
  void fillActuation(const CycleResults& r) noexcept;
  void fillEnvironment(const CycleResults& r) noexcept;

  FaultCounters faults_{};
  AidSourceSummary magAidSummary_{};
  AidSourceSummary sunAidSummary_{};
  CycleOutputs out_{};  // written every cycle, never read back
};

}  // namespace adcs::flight
