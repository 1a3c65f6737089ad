#include "adcs/flight/residual_dipole.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::flight {

namespace {
using Mat6 = Eigen::Matrix<double, 6, 6>;

bool finite(const Vec3& v) noexcept { return v.allFinite(); }
}  // namespace

Vec3 ResidualDipoleEstimator::dipoleSigma_B() const noexcept {
  return P_.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
}

bool ResidualDipoleEstimator::update(const Vec3& omega_B, const Vec3& b_B, const Vec3& mCmd_B, const Vec3& m0_B,
                                     const Vec3& J, double dt, const ResidualDipoleParameters& p) noexcept {
  if (!finite(omega_B) || !finite(b_B) || !finite(mCmd_B) || !(dt > 0.0) || !(J.minCoeff() > 0.0)) return false;
  const double r = p.gyroSigma_radps * p.gyroSigma_radps;
  if (!initialised_) {
    m_ = m0_B;
    P_.setZero();
    P_.diagonal().tail<3>().setConstant(p.initSigma_Am2 * p.initSigma_Am2);
    initialised_ = true;
    rateValid_ = false;
  }
  if (!rateValid_) {
    w_ = omega_B;
    P_.topLeftCorner<3, 3>() = Mat3::Identity() * r;
    P_.topRightCorner<3, 3>().setZero();
    P_.bottomLeftCorner<3, 3>().setZero();
    rateValid_ = true;
    lastB_ = b_B;
    lastCmd_ = mCmd_B;
    return true;
  }

  // Predict over the interval that just ended, with the field and the command that held during it.
  const Vec3 Jinv = J.cwiseInverse();
  const Vec3 Jw = J.cwiseProduct(w_);
  const Vec3 torque = (lastCmd_ + m_).cross(lastB_) - w_.cross(Jw);  // eq. 61 + Euler
  const Vec3 wPred = w_ + dt * Jinv.cwiseProduct(torque);
  Mat6 F = Mat6::Identity();
  // d(-w x Jw)/dw = -skew(w) J + skew(Jw); d(m x B)/dm = -skew(B).
  F.topLeftCorner<3, 3>() += dt * Jinv.asDiagonal() * (skew(Jw) - skew(w_) * J.asDiagonal().toDenseMatrix());
  F.topRightCorner<3, 3>() = -dt * Jinv.asDiagonal() * skew(lastB_);
  Mat6 Q = Mat6::Zero();
  const Vec3 qw = (dt * p.torqueSigma_Nm * Jinv).cwiseAbs2();  // a white torque held over the step
  Q.diagonal().head<3>() = qw;
  Q.diagonal().tail<3>().setConstant(p.dipoleRandomWalk_Am2PerRtS * p.dipoleRandomWalk_Am2PerRtS * dt);
  P_ = F * P_ * F.transpose() + Q;
  w_ = wPred;

  // Update with the gyro (H = [I 0]); an outlier (p.outlierSigmas, 5 sigma) is counted and skipped.
  const Vec3 y = omega_B - w_;
  const Mat3 S = P_.topLeftCorner<3, 3>() + Mat3::Identity() * r;
  const Mat3 Sinv = S.inverse();
  if (y.dot(Sinv * y) > p.outlierSigmas * p.outlierSigmas * 3.0) {
    ++rejected_;
    rateValid_ = false;  // re-acquire the rate from the next sample; keep the dipole
  } else {
    const Eigen::Matrix<double, 6, 3> K = P_.leftCols<3>() * Sinv;
    w_ += K.topRows<3>() * y;
    m_ += K.bottomRows<3>() * y;
    Mat6 IKH = Mat6::Identity();
    IKH.leftCols<3>() -= K;
    P_ = IKH * P_ * IKH.transpose() + K * (r * Mat3::Identity()) * K.transpose();  // Joseph form
    P_ = 0.5 * (P_ + P_.transpose());
  }
  m_ = m_.cwiseMax(-p.maxDipole_Am2).cwiseMin(p.maxDipole_Am2);
  lastB_ = b_B;
  lastCmd_ = mCmd_B;
  return true;
}

}  // namespace adcs::flight
