#include "adcs/flight/mode_manager.hpp"

#include <cmath>

namespace adcs::flight {

const char* modeName(Mode m) noexcept {
  switch (m) {
    case Mode::Safe: return "safe";
    case Mode::Standby: return "standby";
    case Mode::Detumbling: return "detumbling";
    case Mode::Nominal: return "nominal";
  }
  return "unknown";
}

void ModeManager::enter(Mode m) noexcept {
  if (m != mode_) changed_ = true;
  mode_ = m;
  rateLowTimer_s_ = 0.0;
  rateHighTimer_s_ = 0.0;
  standbyRateTimer_s_ = 0.0;
  diagFailTimer_s_ = 0.0;
}

Mode ModeManager::update(const ModeInputs& in, const ModeParameters& p) noexcept {
  changed_ = false;
  const double dt = (in.dt > 0.0 && std::isfinite(in.dt)) ? in.dt : 0.0;
  // Dwell timers use >= dwell so that a zero dwell means "this cycle".
  const auto held = [](double timer, double dwell) { return timer >= dwell - 1e-9; };

  // (Detumbling / Stand-by / Nominal) -> Safe: battery below threshold, from any mode, immediately.
  if (in.batteryUsable && in.stateOfCharge < p.safeBatteryEnter) {
    enter(Mode::Safe);
    return mode_;
  }
  switch (mode_) {
    case Mode::Safe:
      if (in.batteryUsable && in.stateOfCharge > p.safeBatteryExit) enter(Mode::Standby);
      break;

    case Mode::Standby: {
      const bool high = in.rateMagnitudeValid && in.rateMagnitude_radps > p.standbyToDetumbleRate_radps;
      standbyRateTimer_s_ = high ? standbyRateTimer_s_ + dt : 0.0;
      const bool commanded = in.request == ModeRequest::Detumbling || in.request == ModeRequest::Nominal;
      const bool automatic = p.autoDetumbleFromStandby && high && held(standbyRateTimer_s_, p.standbyToDetumbleDwell_s);
      // "provided that no fault in detumbling mode has been detected"
      if ((commanded || automatic) && in.detumbleDiagnosticsOk) enter(Mode::Detumbling);
      break;
    }

    case Mode::Detumbling: {
      if (in.request == ModeRequest::Standby) {
        enter(Mode::Standby);
        break;
      }
      diagFailTimer_s_ = in.detumbleDiagnosticsOk ? 0.0 : diagFailTimer_s_ + dt;
      if (!in.detumbleDiagnosticsOk && held(diagFailTimer_s_, p.diagnosticsFailDwell_s)) {
        enter(Mode::Standby);
        break;
      }
      const bool low = in.bdotRateValid && in.bdotRate_B_radps.cwiseAbs().maxCoeff() < p.detumbleToNominalRate_radps;
      rateLowTimer_s_ = low ? rateLowTimer_s_ + dt : 0.0;
      // Diagnostic cross-check (docs/flight.md): eq. 3 sees only the rate normal to b, so a spin about
      // the field line would pass the B-dot test; the bias-corrected gyro (bias of eq. 20-23) must
      // agree that every axis is below the same 0.035 rad/s.
      const bool gyroAgrees = !in.nominalRateValid ||
                              in.nominalRate_B_radps.cwiseAbs().maxCoeff() < p.detumbleToNominalRate_radps;
      if (low && held(rateLowTimer_s_, p.detumbleToNominalDwell_s) && in.nominalDiagnosticsOk && in.estimatorReady &&
          gyroAgrees) {
        enter(Mode::Nominal);
      }
      break;
    }

    case Mode::Nominal: {
      if (in.request == ModeRequest::Standby) {
        enter(Mode::Standby);
        break;
      }
      if (in.request == ModeRequest::Detumbling) {
        enter(Mode::Detumbling);
        break;
      }
      diagFailTimer_s_ = in.nominalDiagnosticsOk ? 0.0 : diagFailTimer_s_ + dt;
      if (!in.nominalDiagnosticsOk && held(diagFailTimer_s_, p.diagnosticsFailDwell_s)) {
        enter(Mode::Standby);
        break;
      }
      const bool high = in.nominalRateValid && in.nominalRate_B_radps.cwiseAbs().maxCoeff() > p.nominalToDetumbleRate_radps;
      rateHighTimer_s_ = high ? rateHighTimer_s_ + dt : 0.0;
      if (high && held(rateHighTimer_s_, p.nominalToDetumbleDwell_s)) enter(Mode::Detumbling);
      break;
    }
  }
  return mode_;
}

}  // namespace adcs::flight
