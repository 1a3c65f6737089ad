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
// Commissioning starts in Stand-by (startInDetumbling = false).
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct ModeInputs {
  double dt{0.1};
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
  void reset(Mode initial) noexcept { *this = ModeManager(initial); }

 private:
  void enter(Mode m) noexcept;
  Mode mode_;
  bool changed_{false};
  double rateLowTimer_s_{0.0};
  double rateHighTimer_s_{0.0};
  double standbyRateTimer_s_{0.0};
  double diagFailTimer_s_{0.0};
};

const char* modeName(Mode m) noexcept;

}  // namespace adcs::flight
