#include "adcs/flight/detumbling.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::flight {

Vec3 rateFromBdot(const Vec3& b_B, const Vec3& bdot_B) noexcept {
  const double b2 = b_B.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  return skew(b_B) * (-bdot_B) / b2;
}

bool BdotEstimator::update(const Vec3& b, double dt, double bdotTau_s, double rateTau_s, double maxGap_s) noexcept {
  // A gap of more than maxGap_s (missed cycles, time set) restarts the difference: eq. 32 assumes 0.1 s.
  if (!havePrevious_ || !(dt > 0.0) || dt > maxGap_s) {
    previous_ = b;
    havePrevious_ = true;
    haveFiltered_ = false;
    return false;
  }
  bdotRaw_ = (b - previous_) / dt;  // eq. 32
  previous_ = b;
  omegaRaw_ = rateFromBdot(b, bdotRaw_);  // eq. 3
  if (!haveFiltered_) {
    bdotFiltered_ = bdotRaw_;
    omegaFiltered_ = omegaRaw_;
    haveFiltered_ = true;
  } else {
    const double aB = bdotTau_s > 0.0 ? dt / (bdotTau_s + dt) : 1.0;
    const double aW = rateTau_s > 0.0 ? dt / (rateTau_s + dt) : 1.0;
    bdotFiltered_ += aB * (bdotRaw_ - bdotFiltered_);
    omegaFiltered_ += aW * (omegaRaw_ - omegaFiltered_);
  }
  return true;
}

Vec3 gyroDetumbleDipole(const Vec3& omega_B, const Vec3& b_B, const Vec3& maxDipole_Am2, double gain) noexcept {
  const double b2 = b_B.squaredNorm();
  if (!(b2 > 0.0)) return Vec3::Zero();
  const Vec3 e = b_B / std::sqrt(b2);
  const Vec3 tauUnit = -(omega_B - e * e.dot(omega_B));  // eq. 3.4 with k_b = 1
  const Vec3 mUnit = b_B.cross(tauUnit) / b2;            // eq. 82
  if (gain > 0.0) return gain * mUnit;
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
