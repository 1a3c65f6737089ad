#include "adcs/flight/gyro_thermal.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::flight {

bool GyroThermalModel::offer(double t_s, double T_K, const Vec3& bias_B_radps, const GyroThermalParameters& p) noexcept {
  if (!std::isfinite(t_s) || !std::isfinite(T_K) || !bias_B_radps.allFinite()) return false;
  if (!started_) {
    started_ = true;
    tRef_K_ = T_K;
    tMin_K_ = tMax_K_ = T_K;
  } else if (t_s - lastSample_s_ < p.samplePeriod_s) {
    return false;
  }
  lastSample_s_ = t_s;
  // One regressor for the three axes, so one covariance serves them all (RLS with forgetting lambda).
  const double lambda = std::exp(-p.samplePeriod_s / p.forgetTime_s);
  const Eigen::Vector2d x(1.0, T_K - tRef_K_);
  const Eigen::Vector2d Px = P_ * x;
  const double denom = lambda + x.dot(Px);
  const Eigen::Vector2d gain = Px / denom;
  for (int i = 0; i < 3; ++i) {
    const double e = bias_B_radps[i] - x.dot(theta_.col(i));
    theta_.col(i) += gain * e;
    // A-priori residual, weighted like the regression (first sample: its own square).
    residualVar_[i] = n_ == 0 ? e * e : lambda * residualVar_[i] + (1.0 - lambda) * e * e;
  }
  P_ = (P_ - gain * Px.transpose()) / lambda;
  P_ = 0.5 * (P_ + P_.transpose());
  tMin_K_ = std::min(tMin_K_, T_K);
  tMax_K_ = std::max(tMax_K_, T_K);
  ++n_;
  return true;
}

Vec3 GyroThermalModel::coefficient(const GyroThermalParameters& p) const noexcept {
  if (!p.enabled || n_ < p.minSamples || span_K() < p.minSpan_K) return Vec3::Zero();
  const Vec3 k = theta_.row(1).transpose();
  return k.cwiseMax(-p.maxCoeff_radpsPerK).cwiseMin(p.maxCoeff_radpsPerK);
}

Vec3 GyroThermalModel::coefficientSigma(const GyroThermalParameters& p) const noexcept {
  if (!p.enabled) return Vec3::Zero();
  if (n_ < p.minSamples || span_K() < p.minSpan_K) return Vec3::Constant(p.coeffSigmaFloor_radpsPerK);
  const double pkk = std::max(0.0, P_(1, 1));
  Vec3 s = (residualVar_ * pkk).cwiseSqrt();
  return s.cwiseMax(p.coeffSigmaFloor_radpsPerK).cwiseMin(p.maxCoeff_radpsPerK);
}

}  // namespace adcs::flight
