#include "adcs/flight/mekf.hpp"

#include <cmath>

#include <Eigen/LU>

namespace adcs::flight {

Mat6 errorStateJacobian(const Vec3& w) noexcept {
  Mat6 f = Mat6::Zero();
  f.block<3, 3>(0, 0) = -skew(w);
  f.block<3, 3>(0, 3) = Mat3::Identity();
  return f;
}

void expmBlockUpperTriangular(const Mat6& a11, const Mat6& a12, const Mat6& a22, Mat6& e11, Mat6& e12,
                              Mat6& e22) noexcept {
  // Scaling: bring the 1-norm of the whole matrix to <= 0.5, then Taylor to order 10 (error < 1e-16
  // relative at that norm), then square back. Powers keep the block upper-triangular form:
  // [[X, Y], [0, Z]] * [[A11, A12], [0, A22]] = [[X A11, X A12 + Y A22], [0, Z A22]].
  const double norm1 = std::max(a11.cwiseAbs().colwise().sum().maxCoeff() + 0.0,
                                (a12.cwiseAbs().colwise().sum() + a22.cwiseAbs().colwise().sum()).maxCoeff());
  int squarings = 0;
  double scale = 1.0;
  while (norm1 * scale > 0.5 && squarings < 30) {
    scale *= 0.5;
    ++squarings;
  }
  const Mat6 s11 = a11 * scale, s12 = a12 * scale, s22 = a22 * scale;
  Mat6 p11 = Mat6::Identity(), p12 = Mat6::Zero(), p22 = Mat6::Identity();  // current term
  e11 = Mat6::Identity();
  e12 = Mat6::Zero();
  e22 = Mat6::Identity();
  for (int k = 1; k <= 10; ++k) {
    const double inv = 1.0 / static_cast<double>(k);
    const Mat6 n12 = (p11 * s12 + p12 * s22) * inv;
    p11 = (p11 * s11) * inv;
    p22 = (p22 * s22) * inv;
    p12 = n12;
    e11 += p11;
    e12 += p12;
    e22 += p22;
  }
  for (int i = 0; i < squarings; ++i) {
    const Mat6 n12 = e11 * e12 + e12 * e22;
    e11 = e11 * e11;
    e22 = e22 * e22;
    e12 = n12;
  }
}

Discrete discretiseVanLoan(const Vec3& w, double sigmaV2, double sigmaU2, double dt) noexcept {
  const Mat6 f = errorStateJacobian(w);
  Mat6 gqg = Mat6::Zero();  // G Q G^T with G = I6
  gqg.block<3, 3>(0, 0) = sigmaV2 * Mat3::Identity();
  gqg.block<3, 3>(3, 3) = sigmaU2 * Mat3::Identity();
  Mat6 b11, b12, b22;
  const Mat6 a11 = -f * dt;
  const Mat6 a12 = gqg * dt;
  const Mat6 a22 = f.transpose() * dt;
  expmBlockUpperTriangular(a11, a12, a22, b11, b12, b22);
  Discrete d;
  d.phi = b22.transpose();
  d.qd = d.phi * b12;
  d.qd = 0.5 * (d.qd + d.qd.transpose()).eval();
  return d;
}

Discrete discretiseFirstOrder(const Vec3& w, double sigmaV2, double sigmaU2, double dt) noexcept {
  Discrete d;
  d.phi = Mat6::Identity() + errorStateJacobian(w) * dt;
  d.qd = Mat6::Zero();
  d.qd.block<3, 3>(0, 0) = sigmaV2 * dt * Mat3::Identity();
  d.qd.block<3, 3>(3, 3) = sigmaU2 * dt * Mat3::Identity();
  return d;
}

void Mekf::initialise(const Quat& q, const Vec3& bias, double sa, double sb) noexcept {
  q_ = normalized(q);
  bias_B_radps_ = bias;
  P_.setZero();
  P_.block<3, 3>(0, 0) = sa * sa * Mat3::Identity();
  P_.block<3, 3>(3, 3) = sb * sb * Mat3::Identity();
  initialised_ = true;
}

void Mekf::propagateStateOnly(const Vec3& omegaMeas, double dt) noexcept {
  q_ = adcs::flight::propagate(q_, omegaMeas - bias_B_radps_, dt);
}

void Mekf::propagate(const Vec3& omegaMeas, double dt, double sigmaV2, double sigmaU2, Discretisation method) noexcept {
  const Vec3 w = omegaMeas - bias_B_radps_;  // eq. 26: the bias is held constant in the predict step
  const Discrete d = method == Discretisation::VanLoan ? discretiseVanLoan(w, sigmaV2, sigmaU2, dt)
                                                       : discretiseFirstOrder(w, sigmaV2, sigmaU2, dt);
  q_ = adcs::flight::propagate(q_, w, dt);
  P_ = d.phi * P_ * d.phi.transpose() + d.qd;  // Algorithm 4 line 7
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

UpdateResult Mekf::updateGeneric(const Vec3& z, const Vec3& h, const Mat36& H, double sigma, double gate) noexcept {
  UpdateResult r;
  const Vec3 y = z - h;  // eq. 27
  const Mat3 R = sigma * sigma * Mat3::Identity();
  const Mat3 S = H * P_ * H.transpose() + R;
  r.innovation = y;
  r.innovationVariance = S.diagonal();
  Eigen::FullPivLU<Mat3> lu(S);
  if (!lu.isInvertible()) return r;
  const Mat3 Sinv = lu.inverse();
  r.nis = y.dot(Sinv * y);
  if (!std::isfinite(r.nis) || r.nis > gate) return r;  // innovation gate
  const Eigen::Matrix<double, 6, 3> K = P_ * H.transpose() * Sinv;  // Algorithm 5 line 2
  const Vec6 dx = K * y;                                           // line 3
  // Lines 4-7: multiplicative attitude update and additive bias update, then normalise.
  const Quat dq = Quat::fromScalarVector(1.0, 0.5 * dx.head<3>());
  q_ = normalized(multiply(dq, q_));
  bias_B_radps_ += dx.tail<3>();
  // Line 8 in Joseph form (keeps P symmetric positive definite under rounding).
  const Mat6 ikh = Mat6::Identity() - K * H;
  P_ = ikh * P_ * ikh.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  r.accepted = true;
  return r;
}

UpdateResult Mekf::updateVector(const Vec3& z, const Vec3& r_I_m, double sigma, double gate) noexcept {
  const Vec3 h = rotate(q_, r_I_m.normalized());  // eq. 24
  Mat36 H = Mat36::Zero();
  H.block<3, 3>(0, 0) = -skew(h);
  return updateGeneric(z.normalized(), h, H, sigma, gate);
}

bool Mekf::healthy() const noexcept {
  if (!P_.allFinite() || !isFinite(q_) || !bias_B_radps_.allFinite()) return false;
  for (int i = 0; i < 6; ++i) {
    if (!(P_(i, i) > 0.0)) return false;
  }
  return true;
}

void Mekf::inflateAttitude(double sigma_rad) noexcept {
  const double target = sigma_rad * sigma_rad;
  for (int i = 0; i < 3; ++i) {
    const double add = target - P_(i, i);
    if (add > 0.0) P_(i, i) += add;  // a positive diagonal addition keeps P positive definite
  }
}

}  // namespace adcs::flight
