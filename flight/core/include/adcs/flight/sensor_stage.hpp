#pragma once
// Pipeline stage "sensor processing" (docs/flight.md "The cycle as a pipeline"): calibration and
// validity of every sensor (sensor_processing.hpp) and the field-derivative rate estimate of eq. 32 / 3
// (detumbling.hpp), which owns the only state here: the B-dot filter and the length of the current
// magnetometer gap.
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/detumbling.hpp"
#include "adcs/flight/parameters.hpp"
#include "adcs/flight/sensor_processing.hpp"

namespace adcs::flight {

struct SensedState {
  ProcessedSensors sensors{};
  bool bdotReady{false};                 // the filtered eq. 32 / eq. 3 values below are valid
  Vec3 bdot_B_Tps{Vec3::Zero()};         // filtered eq. 32 (held from the last valid cycle otherwise)
  Vec3 omegaBdot_B_radps{Vec3::Zero()};  // filtered eq. 3, the rate normal to b
};

class SensorStage {
 public:
  /// safe: the cycle started in Safe (the magnetometer is off: the B-dot filter holds).
  SensedState process(const CycleInputs& in, const FlightParameters& p, double dt_s, bool safe) noexcept;
  /// A time jump: the field difference restarts.
  void restartDifferences() noexcept { bdot_.reset(); }
  void reset() noexcept {
    bdot_.reset();
    magGap_s_ = 0.0;
  }

 private:
  BdotEstimator bdot_{};
  double magGap_s_{0.0};  // time since the last usable magnetometer sample
};

}  // namespace adcs::flight
