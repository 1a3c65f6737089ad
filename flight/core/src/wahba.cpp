#include "adcs/flight/wahba.hpp"

#include <Eigen/SVD>

namespace adcs::flight {

WahbaResult solveWahba(const Vec3& b1, const Vec3& r1, double a1, const Vec3& b2, const Vec3& r2, double a2) noexcept {
  WahbaResult out;
  const double nb1 = b1.norm(), nr1 = r1.norm(), nb2 = b2.norm(), nr2 = r2.norm();
  if (!(nb1 > 0.0 && nr1 > 0.0 && nb2 > 0.0 && nr2 > 0.0) || !b1.allFinite() || !b2.allFinite() ||
      !r1.allFinite() || !r2.allFinite()) {
    return out;
  }
  const Vec3 ub1 = b1 / nb1, ur1 = r1 / nr1, ub2 = b2 / nb2, ur2 = r2 / nr2;
  // Nearly parallel pairs leave the rotation about them undetermined.
  if (ub1.cross(ub2).norm() < 1e-3 || ur1.cross(ur2).norm() < 1e-3) return out;
  const Mat3 B = a1 * ub1 * ur1.transpose() + a2 * ub2 * ur2.transpose();  // Algorithm 3
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3& U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  const double d = U.determinant() * V.determinant();
  const Mat3 A = U * Eigen::Vector3d(1.0, 1.0, d).asDiagonal() * V.transpose();
  out.q_BI = fromDcm(A);
  out.loss = 0.5 * (a1 * (ub1 - A * ur1).squaredNorm() + a2 * (ub2 - A * ur2).squaredNorm());
  out.ok = out.q_BI.w == out.q_BI.w;  // NaN guard
  return out;
}

void InitialBiasEstimator::addGyro(const Vec3& omega, double dt) noexcept {
  if (count_ == 0) return;
  pendingGyro_rad_ += omega * dt;
  sinceLast_s_ += dt;
}

bool InitialBiasEstimator::wantsSolution(double spacing_s) const noexcept {
  return count_ == 0 || sinceLast_s_ >= spacing_s - 1e-9;
}

void InitialBiasEstimator::addSolution(const Quat& q) noexcept {
  if (count_ > 0 && sinceLast_s_ > 0.0) {
    // Eq. 21: omega_{k-1,k} from the quaternion difference over the interval.
    const Quat dq = multiply(q, conjugate(last_));
    rotationSum_rad_ += -toRotationVector(dq);
    gyroIntegral_rad_ += pendingGyro_rad_;
    span_s_ += sinceLast_s_;
  }
  pendingGyro_rad_.setZero();
  sinceLast_s_ = 0.0;
  last_ = q;
  ++count_;
}

Vec3 InitialBiasEstimator::meanRate() const noexcept {
  return span_s_ > 0.0 ? Vec3(rotationSum_rad_ / span_s_) : Vec3(Vec3::Zero());  // eq. 22 (time-weighted)
}

Vec3 InitialBiasEstimator::bias() const noexcept {
  if (!(span_s_ > 0.0)) return Vec3::Zero();
  return gyroIntegral_rad_ / span_s_ - meanRate();  // eq. 23 with omega_meas = omega + beta
}

}  // namespace adcs::flight
