#include "adcs/flight/sensor_stage.hpp"

namespace adcs::flight {

SensedState SensorStage::process(const CycleInputs& in, const FlightParameters& p, double dt_s, bool safe) noexcept {
  SensedState out{processSensors(in, p.sensor)};  // built in place (no copy)
  const ProcessedSensors& s = out.sensors;
  // B-dot (eq. 32, eq. 3). A missing sample does not restart the difference: the gap is bridged up to
  // detumble.bdotMaxGap, so 10 % random frame loss keeps the eq. 3 rate estimate alive
  // (docs/reliability.md finding 6).
  const DetumbleParameters& d = p.detumble;
  if (!safe && s.magUsable) {
    bdot_.update(s.magField_B_T, dt_s + magGap_s_, d.bdotFilterTimeConstant_s, d.rateFilterTimeConstant_s,
                 d.bdotMaxGap_s);
    magGap_s_ = 0.0;
  } else if (!s.magUsable) {
    magGap_s_ += dt_s;
    if (magGap_s_ > d.bdotMaxGap_s) bdot_.reset();
  }
  out.bdotReady = bdot_.ready();
  out.bdot_B_Tps = bdot_.bdot_B_Tps();
  out.omegaBdot_B_radps = bdot_.omega_B_radps();
  return out;
}

}  // namespace adcs::flight
