#include "adcs/flight/mode_stage.hpp"

namespace adcs::flight {

ModeInputs modeInputs(const CycleInputs& in, const SensedState& sensed, const Environment& env,
                      const EstimatorPrior& prior, double dt_s, const FlightParameters& p) noexcept {
  const ProcessedSensors& s = sensed.sensors;
  const EphemerisState& eph = env.eph;
  ModeInputs mi;
  mi.dt_s = dt_s;
  mi.batteryUsable = s.batteryUsable;
  mi.stateOfCharge = in.battery.stateOfCharge;
  mi.request = in.commands.modeRequest;
  const bool gyroLaw = p.detumble.law == DetumbleLaw::GyroProjected;
  mi.detumbleDiagnosticsOk = s.magUsable && (!gyroLaw || s.gyroUsable);
  mi.nominalDiagnosticsOk = s.magUsable && s.gyroUsable && eph.orbitValid && eph.fieldValid && !s.nanInInputs;
  mi.estimatorReady = prior.ready;
  const Vec3& biasNow = prior.gyroBias_B_radps;
  if (s.gyroUsable) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = (s.omega_B_radps - biasNow).norm();
  } else if (sensed.bdotReady) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = sensed.omegaBdot_B_radps.norm();
  } else if (s.gyroSaturated) {
    mi.rateMagnitudeValid = true;
    mi.rateMagnitude_radps = in.gyro.range_radps;  // at least the full scale
  }
  mi.bdotRateValid = sensed.bdotReady;
  mi.bdotRate_B_radps = sensed.omegaBdot_B_radps;
  mi.nominalRateValid = s.gyroUsable || s.gyroSaturated;
  mi.nominalRate_B_radps = s.gyroSaturated ? Vec3::Constant(in.gyro.range_radps) : Vec3(s.omega_B_radps - biasNow);
  return mi;
}

ModeDecision ModeStage::update(const CycleInputs& in, const SensedState& sensed, const Environment& env,
                               const EstimatorPrior& prior, double dt_s, const FlightParameters& p) noexcept {
  const Mode previous = modes_.mode();
  ModeDecision d;
  d.mode = modes_.update(modeInputs(in, sensed, env, prior, dt_s, p), p.mode);
  d.changed = d.mode != previous;
  d.estimate = d.mode == Mode::Standby || d.mode == Mode::Nominal ||
               (d.mode == Mode::Detumbling && modes_.detumbleRateConditionMet());
  return d;
}

}  // namespace adcs::flight
