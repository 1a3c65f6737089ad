#pragma once
// Pipeline stage "mode management" (docs/flight.md "The cycle as a pipeline"): the mode manager's
// inputs from this cycle's sensors, ephemeris and the estimator's state at the start of the cycle, the
// mode for this cycle (mode_manager.hpp), and whether the estimator runs in it.
#include "adcs/flight/attitude_determination.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/ephemeris_stage.hpp"
#include "adcs/flight/mode_manager.hpp"
#include "adcs/flight/parameters.hpp"
#include "adcs/flight/sensor_stage.hpp"

namespace adcs::flight {

struct ModeDecision {
  Mode mode{Mode::Standby};  // this cycle's
  bool changed{false};
  // Estimation runs in Stand-by and Nominal, and in Detumbling once the rates are low (so that the
  // initial state of the Nominal mode is ready when the trigger fires, JNANAM "Nominal mode").
  bool estimate{false};
};

/// The mode manager's view of this cycle (exposed for tests).
ModeInputs modeInputs(const CycleInputs& in, const SensedState& sensed, const Environment& env,
                      const EstimatorPrior& prior, double dt_s, const FlightParameters& p) noexcept;

class ModeStage {
 public:
  explicit ModeStage(Mode initial) noexcept : modes_(initial) {}
  /// The mode the cycle starts in (last cycle's).
  [[nodiscard]] Mode mode() const noexcept { return modes_.mode(); }
  ModeDecision update(const CycleInputs& in, const SensedState& sensed, const Environment& env,
                      const EstimatorPrior& prior, double dt_s, const FlightParameters& p) noexcept;
  void reset(Mode initial) noexcept { modes_.reset(initial); }

 private:
  ModeManager modes_;
};

}  // namespace adcs::flight
