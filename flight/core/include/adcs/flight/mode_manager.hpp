#pragma once
// ADCS mode manager (JNANAM "ADCS mode definitions", "Triggers", "ADCS mode sequence").
//   any -> Safe            battery SoC < safeBatteryEnter (immediate)
//   Safe -> Stand-by       SoC > safeBatteryExit (hysteresis; the seed is silent, docs/flight.md)
//   Detumbling/Nominal -> Stand-by   diagnostics failed for diagnosticsFailDwell, or OBC request
//   Stand-by -> Detumbling OBC request (Detumbling or Nominal), or |omega| > 2.72 rad/s for
//                          standbyToDetumbleDwell, provided the detumbling diagnostics pass
//   Detumbling -> Nominal  B-dot rate estimate < 0.035 rad/s on every axis for detumbleToNominalDwell
//                          and the nominal diagnostics pass (estimator initialised, gyro, orbit, and
//                          the bias-corrected gyro below 0.035 rad/s on every axis too)
//   Nominal -> Detumbling  any axis of omega > 0.087 rad/s for nominalToDetumbleDwell, or OBC request
//   Stand-by -> Detumbling automatic recovery (ours, docs/flight.md): Stand-by entered because the
//                          diagnostics failed returns to Detumbling once the detumbling diagnostics have
//                          passed again for diagnosticsFailDwell; Nominal is then re-entered by its own
//                          trigger. At most mode.autoRecoveryLimit times in a row (an intermittent
//                          sensor must not make the modes oscillate); an OBC request or
//                          mode.autoRecoveryForget of healthy operation resets the count. Not after an
//                          OBC Stand-by or Safe.
// Dwell timers: a cycle that measures the condition false restarts the dwell; a cycle without the
// measurement (frame missing, estimate not ready) holds it (neither advances nor restarts). A gap
// longer than diagnosticsFailDwell ends in Stand-by anyway, which restarts every timer.
// Commissioning starts in Stand-by (startInDetumbling = false).
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct ModeInputs {
  double dt_s{0.1};
  bool batteryUsable{false};
  double stateOfCharge{1.0};
  ModeRequest request{ModeRequest::None};
  bool detumbleDiagnosticsOk{false};  // magnetometer usable (and actuators available)
  bool nominalDiagnosticsOk{false};   // mag + gyro usable, orbit available, no NaN
  bool estimatorReady{false};         // MEKF initialised (Wahba + eq. 20-23 done)
  bool rateMagnitudeValid{false};
  double rateMagnitude_radps{0.0};    // |omega| for the Stand-by trigger (gyro, else B-dot estimate)
  bool bdotRateValid{false};
  Vec3 bdotRate_B_radps{Vec3::Zero()};  // eq. 3 estimate (Detumbling -> Nominal)
  bool nominalRateValid{false};
  Vec3 nominalRate_B_radps{Vec3::Zero()};  // estimated omega_BI (Nominal -> Detumbling)
};

class ModeManager {
 public:
  explicit ModeManager(Mode initial = Mode::Standby) noexcept : mode_(initial) {}
  /// Evaluate the triggers for one cycle; returns the mode for this cycle.
  Mode update(const ModeInputs& in, const ModeParameters& p) noexcept;
  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  [[nodiscard]] bool changed() const noexcept { return changed_; }
  /// True while the Detumbling -> Nominal rate condition currently holds (the estimator may start).
  [[nodiscard]] bool detumbleRateConditionMet() const noexcept { return rateLowTimer_s_ > 0.0; }
  /// Stand-by after failed diagnostics, waiting for the sensors to pass again (automatic recovery).
  [[nodiscard]] bool recoveryPending() const noexcept { return recoverPending_; }
  /// Automatic recoveries since the last OBC request or long healthy period.
  [[nodiscard]] int autoRecoveries() const noexcept { return recoveries_; }
  void reset(Mode initial) noexcept { *this = ModeManager(initial); }

 private:
  void enter(Mode m) noexcept;
  void fallBack(const ModeParameters& p) noexcept;
  void healthy(bool ok, double dt_s, const ModeParameters& p) noexcept;
  void updateSafe(const ModeInputs& in, const ModeParameters& p) noexcept;
  void updateStandby(const ModeInputs& in, double dt_s, const ModeParameters& p) noexcept;
  void updateDetumbling(const ModeInputs& in, double dt_s, const ModeParameters& p) noexcept;
  void updateNominal(const ModeInputs& in, double dt_s, const ModeParameters& p) noexcept;
  Mode mode_;
  bool changed_{false};
  double rateLowTimer_s_{0.0};
  double rateHighTimer_s_{0.0};
  double standbyRateTimer_s_{0.0};
  double diagFailTimer_s_{0.0};
  double recoverTimer_s_{0.0};   // Stand-by: detumbling diagnostics passing since
  double healthyTimer_s_{0.0};   // Detumbling/Nominal: diagnostics passing since
  bool recoverPending_{false};
  int recoveries_{0};
};

const char* modeName(Mode m) noexcept;

}  // namespace adcs::flight
