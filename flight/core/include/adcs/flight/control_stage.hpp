#pragma once
// Pipeline stage "control and allocation" (docs/flight.md "The cycle as a pipeline"): the online
// residual dipole (residual_dipole.hpp) that eq. 86 subtracts, the magnetic LQR's background sweep
// (magnetic_lqr.hpp), the mode's law (B-dot or the gyro law in Detumbling; LQR with its rate-damping
// fallback, PD or Lovera-Astolfi in Nominal; eq. 86 alone otherwise), saturation (Algorithm 6 / eq. 83),
// and the PWM and coil telemetry of the dipole that goes to the coils. It owns that last dipole: the
// residual filter's input of the next cycle.
#include <cstdint>

#include "adcs/flight/allocation.hpp"
#include "adcs/flight/attitude_determination.hpp"
#include "adcs/flight/cycle_time.hpp"
#include "adcs/flight/ephemeris_stage.hpp"
#include "adcs/flight/guidance_stage.hpp"
#include "adcs/flight/magnetic_lqr.hpp"
#include "adcs/flight/parameters.hpp"
#include "adcs/flight/rate_filter.hpp"
#include "adcs/flight/residual_dipole.hpp"
#include "adcs/flight/sensor_stage.hpp"

namespace adcs::flight {

/// What the control stage reads from the stages before it.
struct ControlInputs {
  const CycleTime& time;
  Mode mode;
  bool safe;  // the cycle started in Safe
  const SensedState& sensed;
  const Environment& env;
  const EstimatorPrior& prior;  // the gyro detumbling law removes the bias of the cycle's start
  const AttitudeEstimate& estimate;
  const PointingTarget& pointing;
};

struct ActuatorCommand {
  Vec3 dipole_B_Am2{Vec3::Zero()};  // after compensation and saturation
  Vec3 torque_B_Nm{Vec3::Zero()};   // the controller's torque (zero for the dipole laws' Detumbling)
  bool saturated{false};
  Vec3 residualDipoleEstimate_B_Am2{Vec3::Zero()};  // what eq. 86 subtracts: the online estimate or m_hat
  bool residualEstimationEnabled{false};  // actuator.residualEstimation
  bool residualEstimateActive{false};     // the online estimate is what eq. 86 subtracts this cycle
  Vec3 residualDipoleSigma_B_Am2{Vec3::Zero()};  // its 1-sigma per axis; zero when not active
  std::uint32_t residualRejected{0};      // gyro outliers the estimator skipped since power-on
  bool lqrFallback{false};     // Nominal on rate damping: no LQR gain table yet
  bool lqrRateLimited{false};  // Nominal on rate damping: |omega_BT| above control.lqrRateLimit
  bool pointingGated{false};   // Nominal on rate damping: the estimator is not converged (pointing gate)
  LqrCounters lqr{};

  /// The NaN guard: nothing is commanded.
  void discard() noexcept {
    dipole_B_Am2.setZero();
    torque_B_Nm.setZero();
    saturated = false;
  }
};

/// The coil drive of a commanded dipole (eq. 87-90, the ICD's PWM).
struct CoilDrive {
  PwmCommand pwm{};
  std::int64_t actuationWindow_ns{0};
  Vec3 torqueExpected_B_Nm{Vec3::Zero()};  // dipole x measured field (eq. 33)
  CoilTelemetry coils{};
};

/// The pointing gate's condition (issue 14 item 3, docs/flight.md "Pointing gate"): the estimate is
/// converged this cycle. ControlStage latches it until the estimate is lost or reset.
bool pointingGateOpen(const AttitudeEstimate& estimate, const FlightParameters& p) noexcept;

class ControlStage {
 public:
  ActuatorCommand update(const ControlInputs& in, const OnboardEphemeris& ephemeris, const FlightParameters& p) noexcept;
  /// The dipole that goes to the coils this cycle (after the NaN guard): PWM and telemetry, and the
  /// residual filter's input of the next cycle.
  CoilDrive actuate(const Vec3& dipole_B_Am2, const ProcessedSensors& s, const ActuatorParameters& p) noexcept;
  /// The LQR's plan restarts (time jump, profile change).
  void restartPlan() noexcept { lqr_.reset(); }
  void reset() noexcept;

 private:
  void estimateResidualDipole(const ControlInputs& in, const FlightParameters& p) noexcept;
  /// The LQR's rate this cycle: omega_BT through LqrRateFilter (control.lqrRateFilterTime), or as measured.
  /// actuator: this cycle's set (its residualDipole is the online estimate when that is in use).
  void filterLqrRate(const ControlInputs& in, const ActuatorParameters& actuator, const FlightParameters& p) noexcept;
  void detumble(const ControlInputs& in, const ActuatorParameters& actuator, const FlightParameters& p,
                ActuatorCommand& out) const noexcept;
  void point(const ControlInputs& in, const ActuatorParameters& actuator, const FlightParameters& p,
             ActuatorCommand& out) const noexcept;
  /// Rate damping relative to the target with gain k [N m s], eq. 86, eq. 83 (the pointing gate's hold).
  void dampRate(const ControlInputs& in, const ActuatorParameters& actuator, double k_Nms,
                ActuatorCommand& out) const noexcept;
  void pointLqr(const ControlInputs& in, const Quat& dq, const ActuatorParameters& actuator, const FlightParameters& p,
                ActuatorCommand& out) const noexcept;

  MagneticLqr lqr_{};
  ResidualDipoleEstimator residual_{};
  Vec3 residualBias_B_radps_{Vec3::Zero()};  // the MEKF bias the residual filter's rate state was built on
  Vec3 lastDipole_B_Am2_{Vec3::Zero()};      // the dipole in the coils since the last cycle
  LqrRateFilter rateFilter_{};
  Vec3 omegaLqr_BT_B_radps_{Vec3::Zero()};   // the LQR's rate this cycle (filterLqrRate)
  bool pointingGateLatched_{false};          // the estimate has converged since its last (re)initialisation
  ActuatorParameters withEstimate_{};        // scratch: the actuator set with the online residual estimate
};

}  // namespace adcs::flight
