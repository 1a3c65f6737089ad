#include "adcs/flight/detumbling.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::flight {

Vec3 rateFromBdot(const Vec3& b_B_T, const Vec3& bdot_B_Tps) noexcept {
  const double b2 = b_B_T.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  return skew(b_B_T) * (-bdot_B_Tps) / b2;
}

bool BdotEstimator::update(const Vec3& magField_B_T, double dt_s, double bdotTau_s, double rateTau_s, double maxGap_s) noexcept {
  // A gap of more than maxGap_s (missed cycles, time set) restarts the difference: eq. 32 assumes 0.1 s.
  if (!havePrevious_ || !(dt_s > 0.0) || dt_s > maxGap_s) {
    previous_B_T_ = magField_B_T;
    havePrevious_ = true;
    haveFiltered_ = false;
    return false;
  }
  bdotRaw_B_Tps_ = (magField_B_T - previous_B_T_) / dt_s;  // eq. 32
  previous_B_T_ = magField_B_T;
  omegaRaw_B_radps_ = rateFromBdot(magField_B_T, bdotRaw_B_Tps_);  // eq. 3
  if (!haveFiltered_) {
    bdotFiltered_B_Tps_ = bdotRaw_B_Tps_;
    omegaFiltered_B_radps_ = omegaRaw_B_radps_;
    haveFiltered_ = true;
  } else {
    const double aB = bdotTau_s > 0.0 ? dt_s / (bdotTau_s + dt_s) : 1.0;
    const double aW = rateTau_s > 0.0 ? dt_s / (rateTau_s + dt_s) : 1.0;
    bdotFiltered_B_Tps_ += aB * (bdotRaw_B_Tps_ - bdotFiltered_B_Tps_);
    omegaFiltered_B_radps_ += aW * (omegaRaw_B_radps_ - omegaFiltered_B_radps_);
  }
  return true;
}

Vec3 gyroDetumbleDipole(const Vec3& omega_B_radps, const Vec3& b_B_T, const Vec3& maxDipole_Am2, double gain_Nms) noexcept {
  const double b2 = b_B_T.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  const Vec3 e = b_B_T / std::sqrt(b2);
  const Vec3 tauUnit = -(omega_B_radps - e * e.dot(omega_B_radps));  // eq. 3.4 with k_b = 1
  const Vec3 mUnit = b_B_T.cross(tauUnit) / b2;            // eq. 82
  if (gain_Nms > 0.0) return gain_Nms * mUnit;
  // Eq. 3.6: the largest k_b that keeps every coil within its limit (bang-bang on the worst axis).
  double k = 0.0;
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(mUnit[i]) > 1e-300) {
      const double ki = maxDipole_Am2[i] / std::abs(mUnit[i]);
      k = any ? std::min(k, ki) : ki;
      any = true;
    }
  }
  return any ? Vec3(k * mUnit) : Vec3(Vec3::Zero());
}

}  // namespace adcs::flight
