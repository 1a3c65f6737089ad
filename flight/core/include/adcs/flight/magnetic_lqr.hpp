#pragma once
// Time-varying LQR for magnetic-only attitude control (control.law = MagneticLqr, docs/flight.md
// "Magnetic LQR"). Our addition to the seeds: the JNANAM PD (eq. 35) and Lovera-Astolfi (Pegasus eq.
// 3.41) laws do not reach the pointing floors against the plant's eq. 63 residual dipole; the analysis
// is in docs/flight.md "Results and open issues".
//
// Why a time-varying gain: a magnetorquer torques only normal to b, so at any instant the error along
// b is uncontrollable; it becomes controllable as b turns in the target frame (twice per orbit). A
// constant-gain law must stay slow enough to average this out (ω_n ≲ 2 ω0). The finite-horizon LQR of
// the linearised error dynamics with the *predicted* field B_T(t) (on-board SGP4 + IGRF) knows when
// each direction will be controllable and plans for it (Psiaki 2001, "Magnetic torquer attitude
// control via asymptotic periodic linear quadratic regulation", in the receding-horizon form).
//
// Model (small angles, target frame T):
//   x = [θ_T; ω_BT_T],  θ the rotation vector of dq = q_TB (the short way round, as eq. 35),
//   θ' = ω,  J ω' = K_θ θ + K_ω ω + m_T × B_T(t)  (lqrErrorDynamics: gravity gradient and the
//   orbit-rate coupling of the rotating target frame; control.lqrOrbitDynamics = 0 drops them, the
//   double integrator of session 3), discretised on a grid of h seconds with m held (zero-order hold):
//   A_d = e^{A h}, B_d = (∫_0^h e^{A s} ds) [0; -J^-1 [B_T(t)×]].
// The gain is applied in the target frame and rotated to the body: m_B_Am2 = R_BT (-K(t) x), so the
// torque the plan expects is the torque a large error gets as well (tested from 20 deg and 0.01 rad/s).
//
// Receding horizon, computed in the background: a backward Riccati sweep from t0 + H to t0 (terminal
// cost Q) advances a few grid steps per control cycle, so the cycle cost stays bounded; when a sweep
// is done its first kStoredGains gains become the next table, valid from t0. t0 is chosen so that the
// sweep ends before t0. Until the first table is ready the caller falls back to the PD.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "adcs/flight/attitude.hpp"
#include "adcs/flight/ephemeris.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

using LqrGain = Eigen::Matrix<double, 3, 6>;

struct LqrGainTable {
  bool valid{false};
  double t0_s{0.0};  // timeline seconds (timelineSeconds) of gains[0]
  double step_s{5.0};
  std::array<LqrGain, 64> gains{};
};

struct LqrCounters {
  std::uint32_t sweepsCompleted{0};
  std::uint32_t predictionFailures{0};  // a sweep abandoned because the ephemeris could not predict
};

/// Grid steps of one sweep (horizon / grid step, rounded up).
int lqrSweepSteps(const ControlParameters& p) noexcept;
/// Start of a new table after its sweep starts: the sweep's cycles at this period plus one grid step
/// (also what validate() checks against the table's length).
double lqrSweepLead_s(const ControlParameters& p, double controlPeriod_s) noexcept;

/// The continuous error dynamics x' = A x + [0; J^-1 tau_c] of x = [theta_T; omega_BT_T] about B = T
/// for a circular orbit of rate w0: with orbitDynamics, the gravity gradient and the Euler coupling of
/// the rotating target frame (constant in T); without, the double integrator. R_TO: target frame
/// relative to the JNANAM orbit frame.
Eigen::Matrix<double, 6, 6> lqrErrorDynamics(const Vec3& inertiaDiag_kgm2, const Mat3& R_TO, double orbitRate_radps,
                                             bool orbitDynamics) noexcept;

class MagneticLqr {
 public:
  static constexpr int kStoredGains = 64;

  void reset() noexcept;

  /// One cycle of background work: swaps in a finished table once its start time is reached and
  /// runs up to p.lqrStepsPerCycle Riccati steps of the sweep in progress (starting one if none).
  /// (day, frac): this cycle's UTC Julian date; q_TO: target attitude relative to the JNANAM orbit
  /// frame, held over the horizon (exact for nadir and off-nadir, refreshed every sweep otherwise).
  /// maxDipole_Am2: the actuators' limits; the dipole weight of axis i is lqrDipoleWeight (m̄ / m_max,i)²
  /// with m̄ their mean, so a weak coil is asked for less (all equal: R = lqrDipoleWeight I).
  void advance(double jdDay, double jdFraction, double controlPeriod_s, const OnboardEphemeris& eph,
               const Quat& q_TO, const ControlParameters& p, const Vec3& maxDipole_Am2 = Vec3::Ones()) noexcept;

  /// Whether a gain exists for timeline second t.
  [[nodiscard]] bool ready(double t_s) const noexcept;

  /// m_B_Am2 = R_BT (-K(t) [θ; ω_T]) (not saturated, no eq. 86 compensation). Zero when !ready(t).
  [[nodiscard]] Vec3 dipole_B_Am2(double t_s, const Quat& q_TB, const Vec3& omega_BT_B_radps) const noexcept;

  /// K(t) by linear interpolation on the table; zero when !ready(t).
  [[nodiscard]] LqrGain gain(double t_s) const noexcept;

  [[nodiscard]] const LqrCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const LqrGainTable& activeTable() const noexcept { return active_; }

 private:
  void startSweep(double jdDay, double jdFraction, double controlPeriod_s, const Quat& q_TO,
                  const ControlParameters& p, const Vec3& maxDipole_Am2) noexcept;
  bool sweepStep(const OnboardEphemeris& eph) noexcept;  // false: prediction failed
  void buildModel(double orbitRate_radps) noexcept;       // phi_, gamma_ for this sweep

  LqrGainTable active_{};
  LqrGainTable pending_{};
  LqrGainTable building_{};
  bool sweeping_{false};
  int nextIndex_{0};          // grid index of the next backward step (counts down to 0)
  double sweepJdDay_{0.0};    // UTC Julian date of building_.t0 (split)
  double sweepJdFraction_{0.0};
  Mat3 R_TO_{Mat3::Identity()};
  Eigen::Matrix<double, 6, 6> P_{Eigen::Matrix<double, 6, 6>::Zero()};
  Eigen::Matrix<double, 6, 6> Q_{Eigen::Matrix<double, 6, 6>::Zero()};
  Mat3 R_{Mat3::Identity()};
  Vec3 inertia_kgm2_{Vec3::Ones()};
  bool orbitDynamics_{true};
  bool modelReady_{false};
  Eigen::Matrix<double, 6, 6> phi_{Eigen::Matrix<double, 6, 6>::Identity()};    // e^{A h}
  Eigen::Matrix<double, 6, 6> gamma_{Eigen::Matrix<double, 6, 6>::Identity()};  // int_0^h e^{A s} ds
  LqrCounters counters_{};
};

}  // namespace adcs::flight
