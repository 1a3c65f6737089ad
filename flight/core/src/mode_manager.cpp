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
  recoverTimer_s_ = 0.0;
  healthyTimer_s_ = 0.0;
}

namespace {
// One dwell timer step: condition measured true -> advance; measured false -> restart; not measured
// this cycle (valid == false: the frame is missing or the estimate restarting) -> hold. A lost frame
// is no evidence against the condition (docs/flight.md "Modes and triggers").
double dwellStep(double timer, bool valid, bool condition, double dt) noexcept {
  if (!valid) return timer;
  return condition ? timer + dt : 0.0;
}
// Dwell timers use >= dwell so that a zero dwell means "this cycle" (1e-9 s: the rounding of the sum).
bool held(double timer, double dwell) noexcept { return timer >= dwell - 1e-9; }
}  // namespace

// Detumbling/Nominal -> Stand-by because the diagnostics failed: remember it for the recovery.
void ModeManager::fallBack(const ModeParameters& p) noexcept {
  recoverPending_ = recoveries_ < p.autoRecoveryLimit;
  enter(Mode::Standby);
}

// Healthy operation in Detumbling/Nominal: after a long enough stretch the recovery count is forgotten.
void ModeManager::healthy(bool ok, double dt_s, const ModeParameters& p) noexcept {
  healthyTimer_s_ = ok ? healthyTimer_s_ + dt_s : 0.0;
  if (held(healthyTimer_s_, p.autoRecoveryForget_s)) recoveries_ = 0;
}

Mode ModeManager::update(const ModeInputs& in, const ModeParameters& p) noexcept {
  changed_ = false;
  const double dt = (in.dt_s > 0.0 && std::isfinite(in.dt_s)) ? in.dt_s : 0.0;
  // The OBC's word replaces any automatic recovery history.
  if (in.request != ModeRequest::None) recoveries_ = 0;

  // (Detumbling / Stand-by / Nominal) -> Safe: battery below threshold, from any mode, immediately.
  if (in.batteryUsable && in.stateOfCharge < p.safeBatteryEnter) {
    recoverPending_ = false;
    enter(Mode::Safe);
    return mode_;
  }
  switch (mode_) {
    case Mode::Safe: updateSafe(in, p); break;
    case Mode::Standby: updateStandby(in, dt, p); break;
    case Mode::Detumbling: updateDetumbling(in, dt, p); break;
    case Mode::Nominal: updateNominal(in, dt, p); break;
  }
  return mode_;
}

void ModeManager::updateSafe(const ModeInputs& in, const ModeParameters& p) noexcept {
  if (in.batteryUsable && in.stateOfCharge > p.safeBatteryExit) enter(Mode::Standby);
}

void ModeManager::updateStandby(const ModeInputs& in, double dt, const ModeParameters& p) noexcept {
  const bool high = in.rateMagnitudeValid && in.rateMagnitude_radps > p.standbyToDetumbleRate_radps;
  standbyRateTimer_s_ = dwellStep(standbyRateTimer_s_, in.rateMagnitudeValid, high, dt);
  const bool commanded = in.request == ModeRequest::Detumbling || in.request == ModeRequest::Nominal;
  const bool automatic = p.autoDetumbleFromStandby && high && held(standbyRateTimer_s_, p.standbyToDetumbleDwell_s);
  if (in.request == ModeRequest::Standby) recoverPending_ = false;  // the OBC wants Stand-by
  // Automatic recovery: the sensors that failed have passed again for as long as it took to
  // declare them failed (diagnosticsFailDwell).
  recoverTimer_s_ = recoverPending_ && in.detumbleDiagnosticsOk ? recoverTimer_s_ + dt : 0.0;
  const bool recovered = recoverPending_ && held(recoverTimer_s_, p.diagnosticsFailDwell_s);
  // "provided that no fault in detumbling mode has been detected"
  if ((commanded || automatic || recovered) && in.detumbleDiagnosticsOk) {
    if (recovered && !commanded && !automatic) ++recoveries_;
    recoverPending_ = false;
    enter(Mode::Detumbling);
  }
}

void ModeManager::updateDetumbling(const ModeInputs& in, double dt, const ModeParameters& p) noexcept {
  if (in.request == ModeRequest::Standby) {
    enter(Mode::Standby);
    return;
  }
  diagFailTimer_s_ = in.detumbleDiagnosticsOk ? 0.0 : diagFailTimer_s_ + dt;
  if (!in.detumbleDiagnosticsOk && held(diagFailTimer_s_, p.diagnosticsFailDwell_s)) {
    fallBack(p);
    return;
  }
  healthy(in.detumbleDiagnosticsOk, dt, p);
  const bool low = in.bdotRateValid && in.bdotRate_B_radps.cwiseAbs().maxCoeff() < p.detumbleToNominalRate_radps;
  rateLowTimer_s_ = dwellStep(rateLowTimer_s_, in.bdotRateValid, low, dt);
  // Diagnostic cross-check (docs/flight.md): eq. 3 sees only the rate normal to b, so a spin about
  // the field line would pass the B-dot test; the bias-corrected gyro (bias of eq. 20-23) must
  // agree that every axis is below the same 0.035 rad/s.
  const bool gyroAgrees =
      !in.nominalRateValid || in.nominalRate_B_radps.cwiseAbs().maxCoeff() < p.detumbleToNominalRate_radps;
  if (low && held(rateLowTimer_s_, p.detumbleToNominalDwell_s) && in.nominalDiagnosticsOk && in.estimatorReady &&
      gyroAgrees) {
    enter(Mode::Nominal);
  }
}

void ModeManager::updateNominal(const ModeInputs& in, double dt, const ModeParameters& p) noexcept {
  if (in.request == ModeRequest::Standby) {
    enter(Mode::Standby);
    return;
  }
  if (in.request == ModeRequest::Detumbling) {
    enter(Mode::Detumbling);
    return;
  }
  diagFailTimer_s_ = in.nominalDiagnosticsOk ? 0.0 : diagFailTimer_s_ + dt;
  if (!in.nominalDiagnosticsOk && held(diagFailTimer_s_, p.diagnosticsFailDwell_s)) {
    fallBack(p);
    return;
  }
  healthy(in.nominalDiagnosticsOk, dt, p);
  const bool high = in.nominalRateValid && in.nominalRate_B_radps.cwiseAbs().maxCoeff() > p.nominalToDetumbleRate_radps;
  rateHighTimer_s_ = dwellStep(rateHighTimer_s_, in.nominalRateValid, high, dt);
  if (high && held(rateHighTimer_s_, p.nominalToDetumbleDwell_s)) enter(Mode::Detumbling);
}

}  // namespace adcs::flight
