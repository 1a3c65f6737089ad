#pragma once
// Small attitude helpers of the flight software (ARCHITECTURE.md: each side keeps its own; one
// convention test pins them against Eigen, tests/flight/test_flight_attitude.cpp).
//
// Convention: Hamilton product, scalar first, q_BI rotates I into B: x_B = q_BI * x_I * conj(q_BI),
// i.e. dcm_BI = dcm(q_BI) is the active Hamilton rotation matrix (Eigen's toRotationMatrix()).
// Kinematics in this convention: dq_BI/dt = -1/2 [0, omega_BI_B_radps] (x) q_BI.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace adcs::flight {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Unit quaternion, Hamilton, scalar first.
struct Quat {
  double w{1.0};
  double x{0.0};
  double y{0.0};
  double z{0.0};

  [[nodiscard]] Vec3 vec() const noexcept { return {x, y, z}; }
  static Quat identity() noexcept { return {}; }
  static Quat fromScalarVector(double s, const Vec3& v) noexcept { return {s, v.x(), v.y(), v.z()}; }
};

/// Hamilton product a (x) b: rotating by b first, then by a (dcm(a (x) b) = dcm(a) dcm(b)).
inline Quat multiply(const Quat& a, const Quat& b) noexcept {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quat conjugate(const Quat& q) noexcept { return {q.w, -q.x, -q.y, -q.z}; }

inline double norm(const Quat& q) noexcept { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

/// Normalised copy; the identity for a zero or non-finite input (never NaN out of here).
inline Quat normalized(const Quat& q) noexcept {
  const double n = norm(q);
  if (!(n > 1e-12) || !std::isfinite(n)) return Quat::identity();
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

/// The same rotation with a non-negative scalar part (q and -q are one rotation).
inline Quat positiveScalar(const Quat& q) noexcept { return q.w < 0.0 ? Quat{-q.w, -q.x, -q.y, -q.z} : q; }

inline Mat3 skew(const Vec3& v) noexcept {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// dcm_BI of q_BI: x_B = dcm(q_BI) x_I.
inline Mat3 toDcm(const Quat& q) noexcept {
  const double ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Mat3 m;
  m << ww + xx - yy - zz, 2.0 * (xy - wz), 2.0 * (xz + wy),  //
      2.0 * (xy + wz), ww - xx + yy - zz, 2.0 * (yz - wx),   //
      2.0 * (xz - wy), 2.0 * (yz + wx), ww - xx - yy + zz;
  return m;
}

/// x_B = q_BI * x_I (the frame change of ARCHITECTURE.md "Naming").
inline Vec3 rotate(const Quat& q, const Vec3& v) noexcept { return toDcm(q) * v; }

/// Quaternion of a proper orthogonal matrix (Shepperd's method), scalar part >= 0.
Quat fromDcm(const Mat3& dcm) noexcept;

/// Exponential map: the quaternion of the rotation vector phi (angle |phi| about phi/|phi|, active).
Quat fromRotationVector(const Vec3& phi) noexcept;

/// Logarithm map: rotation vector of q (angle in [0, pi]).
Vec3 toRotationVector(const Quat& q) noexcept;

/// Rotation angle of q in [0, pi] rad.
double rotationAngle(const Quat& q) noexcept;

/// Propagate q_BI over dt with a constant omega_BI_B_radps (exact for constant rate):
/// q_BI(t+dt) = exp(-omega dt / 2) (x) q_BI(t).
inline Quat propagate(const Quat& q_BI, const Vec3& omega_BI_B_radps, double dt) noexcept {
  return normalized(multiply(fromRotationVector(-omega_BI_B_radps * dt), q_BI));
}

/// True when every component is finite.
inline bool isFinite(const Quat& q) noexcept {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
inline bool isFinite(const Vec3& v) noexcept { return v.allFinite(); }

}  // namespace adcs::flight
