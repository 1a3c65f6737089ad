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
// Model (small angles, target frame T, symmetric-enough body):
//   x = [θ_T; ω_BT_T],  θ = 2 sign(dq_w) dq_v of dq = q_TB (the PD's error vector, eq. 34-35),
//   θ' = ω,  ω' = J^-1 (m_T × B_T(t)) = -J^-1 [B_T(t)×] m_T,  discretised on a grid of h seconds
//   with m held: A = [I hI; 0 I], B_d = [h²/2 B_c; h B_c].
// The gain is applied in the target frame and rotated to the body: m_B = R_BT (-K(t) x), so the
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

class MagneticLqr {
 public:
  static constexpr int kStoredGains = 64;

  void reset() noexcept;

  /// One cycle of background work: swaps in a finished table once its start time is reached and
  /// runs up to p.lqrStepsPerCycle Riccati steps of the sweep in progress (starting one if none).
  /// (day, frac): this cycle's UTC Julian date; q_TO: target attitude relative to the JNANAM orbit
  /// frame, held over the horizon (exact for nadir and off-nadir, refreshed every sweep otherwise).
  void advance(double jdDay, double jdFraction, double controlPeriod_s, const OnboardEphemeris& eph,
               const Quat& q_TO, const ControlParameters& p) noexcept;

  /// Whether a gain exists for timeline second t.
  [[nodiscard]] bool ready(double t_s) const noexcept;

  /// m_B = R_BT (-K(t) [θ; ω_T]) (not saturated, no eq. 86 compensation). Zero when !ready(t).
  [[nodiscard]] Vec3 dipole_B(double t_s, const Quat& q_TB, const Vec3& omega_BT_B) const noexcept;

  /// K(t) by linear interpolation on the table; zero when !ready(t).
  [[nodiscard]] LqrGain gain(double t_s) const noexcept;

  [[nodiscard]] const LqrCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const LqrGainTable& activeTable() const noexcept { return active_; }

 private:
  void startSweep(double jdDay, double jdFraction, double controlPeriod_s, const Quat& q_TO,
                  const ControlParameters& p) noexcept;
  bool sweepStep(const OnboardEphemeris& eph) noexcept;  // false: prediction failed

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
  Vec3 inertia_{Vec3::Ones()};
  LqrCounters counters_{};
};

}  // namespace adcs::flight
