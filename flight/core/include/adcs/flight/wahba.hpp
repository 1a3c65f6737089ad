#pragma once
// Wahba's problem by SVD (JNANAM eq. 19, Algorithm 3; Markley 1988) and the initial gyro-bias
// estimate from successive solutions (eq. 20-23).
#include "adcs/flight/attitude.hpp"

namespace adcs::flight {

struct WahbaResult {
  bool ok{false};     // false when the vectors are (nearly) parallel or not finite
  Quat q_BI{};
  double loss{0.0};   // eq. 19 at the solution
};

/// Minimise L(A) = 1/2 sum a_i |b_i - A r_i|^2 over rotations A = dcm_BI (eq. 19): B = sum a_i b_i r_i^T,
/// B = U S V^T, A = U diag(1, 1, det U det V) V^T. Inputs need not be unit vectors (they are normalised).
WahbaResult solveWahba(const Vec3& b1_B, const Vec3& r1_I, double a1, const Vec3& b2_B, const Vec3& r2_I,
                       double a2) noexcept;

/// Eq. 20-23 with a configurable spacing: n Wahba solutions are taken `spacing_s` apart; the mean body
/// rate over the span comes from the quaternion differences (eq. 21-22, with this library's kinematics
/// q_k = exp(-omega dt/2) (x) q_{k-1}); the bias is the mean gyro reading minus that rate (eq. 23 with the
/// sign of the gyro model eq. 72: omega_meas = omega + beta).
class InitialBiasEstimator {
 public:
  void reset() noexcept { *this = InitialBiasEstimator{}; }
  /// Feed every cycle: the gyro reading (bias not removed) and dt. A new Wahba solution is requested
  /// (wantsSolution() true) every spacing_s; feed it with addSolution().
  void addGyro(const Vec3& omegaMeas_B_radps, double dt_s) noexcept;
  [[nodiscard]] bool wantsSolution(double spacing_s) const noexcept;
  void addSolution(const Quat& q_BI) noexcept;
  [[nodiscard]] int solutions() const noexcept { return count_; }
  [[nodiscard]] bool done(int n) const noexcept { return count_ >= n; }
  /// Bias estimate (eq. 23) and the last solution; valid when count >= 2.
  [[nodiscard]] Vec3 bias() const noexcept;
  [[nodiscard]] Vec3 meanRate() const noexcept;  // eq. 22
  [[nodiscard]] const Quat& lastSolution() const noexcept { return last_; }

 private:
  int count_{0};
  Quat last_{};
  double sinceLast_s_{0.0};
  double span_s_{0.0};
  Vec3 gyroIntegral_rad_{Vec3::Zero()};     // of gyro readings between the first and last solution
  Vec3 pendingGyro_rad_{Vec3::Zero()};      // since the last solution
  Vec3 rotationSum_rad_{Vec3::Zero()};      // sum of omega_{k-1,k} * dt_k
};

}  // namespace adcs::flight
