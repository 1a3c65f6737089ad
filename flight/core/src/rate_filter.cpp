#include "adcs/flight/rate_filter.hpp"

#include <cmath>

namespace adcs::flight {

const Vec3& LqrRateFilter::update(const Vec3& omegaMeas_BT_B_radps, bool measured, const Vec3& torqueFf_B_Nm,
                                  const Vec3& J_kgm2, double dt_s, double tau_s) noexcept {
  const bool inputsFinite = omegaMeas_BT_B_radps.allFinite() && torqueFf_B_Nm.allFinite() && std::isfinite(dt_s);
  if (!(tau_s > 0.0) || !inputsFinite || !(dt_s > 0.0) || (J_kgm2.array() <= 0.0).any()) {
    // Off, or nothing to propagate with: the measurement itself (a restart once filtering resumes).
    if (omegaMeas_BT_B_radps.allFinite()) omega_BT_B_radps_ = omegaMeas_BT_B_radps;
    valid_ = false;
    return omega_BT_B_radps_;
  }
  if (!valid_) {
    if (!measured) return omega_BT_B_radps_;  // nothing to start from yet
    omega_BT_B_radps_ = omegaMeas_BT_B_radps;
    valid_ = true;
    return omega_BT_B_radps_;
  }
  omega_BT_B_radps_ += dt_s * torqueFf_B_Nm.cwiseQuotient(J_kgm2);  // predict on the commanded torque
  if (measured) {
    const double a = dt_s / (tau_s + dt_s);
    omega_BT_B_radps_ += a * (omegaMeas_BT_B_radps - omega_BT_B_radps_);
  }
  return omega_BT_B_radps_;
}

}  // namespace adcs::flight
