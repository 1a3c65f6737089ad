#pragma once
// Detumbling laws. JNANAM: B-dot m = -K bdot (eq. 31) with bdot by the finite difference of eq. 32
// and the rate estimate of eq. 3 for the Detumbling -> Nominal trigger. Pegasus: gyro-based
// u = -k_b (I - e_b e_b^T) omega (eq. 3.4) with the time-optimal gain k_b* (eq. 3.5-3.6).
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

/// Finite-difference field derivative and rate estimate, with first-order low-pass filters.
class BdotEstimator {
 public:
  /// Feed the calibrated field of this cycle; dt [s] since the previous sample. Returns false while
  /// there is no previous sample (first call, after reset(), or a dt not positive or above maxGap_s,
  /// detumble.bdotMaxGap: eq. 32 assumes the 0.1 s period).
  bool update(const Vec3& magField_B_T, double dt_s, double bdotTau_s, double rateTau_s,
              double maxGap_s = DetumbleParameters{}.bdotMaxGap_s) noexcept;
  void reset() noexcept { havePrevious_ = false; haveFiltered_ = false; }

  [[nodiscard]] bool ready() const noexcept { return haveFiltered_; }
  [[nodiscard]] const Vec3& bdotRaw_B_Tps() const noexcept { return bdotRaw_B_Tps_; }      // eq. 32 [T/s]
  [[nodiscard]] const Vec3& bdot_B_Tps() const noexcept { return bdotFiltered_B_Tps_; }     // filtered [T/s]
  [[nodiscard]] const Vec3& omegaRaw_B_radps() const noexcept { return omegaRaw_B_radps_; }     // eq. 3 [rad/s]
  [[nodiscard]] const Vec3& omega_B_radps() const noexcept { return omegaFiltered_B_radps_; }   // filtered eq. 3

 private:
  bool havePrevious_{false};
  bool haveFiltered_{false};
  Vec3 previous_B_T_{Vec3::Zero()};
  Vec3 bdotRaw_B_Tps_{Vec3::Zero()};
  Vec3 bdotFiltered_B_Tps_{Vec3::Zero()};
  Vec3 omegaRaw_B_radps_{Vec3::Zero()};
  Vec3 omegaFiltered_B_radps_{Vec3::Zero()};
};

/// Eq. 3: omega ~= skew(b) (-bdot) / (b^T b), the rate component normal to b.
Vec3 rateFromBdot(const Vec3& b_B_T, const Vec3& bdot_B_Tps) noexcept;

/// Eq. 31: m = -K bdot (before saturation).
inline Vec3 bdotDipole(const Vec3& bdot_B_Tps, double gain_Am2PerTps) noexcept { return -gain_Am2PerTps * bdot_B_Tps; }

/// Pegasus eq. 3.4-3.6 in dipole form: tau = -k_b (I - e_b e_b^T) omega, m = (b x tau)/|b|^2 (eq. 82),
/// k_b = gain if gain > 0, else the time-optimal k_b* = min_j(m_max_j / |m_j(k_b = 1)|) (eq. 3.6 with
/// currents proportional to dipoles). Returns the unsaturated dipole (already at the limit for k_b*).
Vec3 gyroDetumbleDipole(const Vec3& omega_B_radps, const Vec3& b_B_T, const Vec3& maxDipole_Am2, double gain_Nms) noexcept;

}  // namespace adcs::flight
