#pragma once
// The plant's own attitude helpers (ARCHITECTURE.md: plant and flight keep separate helpers, pinned
// against Eigen by tests/plant/test_plant_convention.cpp so that a shared sign error cannot hide).
//
// Convention (ARCHITECTURE.md "Naming"): a quaternion is stored scalar first, q = [w x y z], Hamilton
// product. q_BI rotates inertial components into body components: x_B = q_BI * x_I * conj(q_BI).
// omega_BI_B_radps is the rate of B relative to I in B components; the kinematics is then
//   d/dt q_BI = -1/2 [0, omega_BI_B_radps] (x) q_BI                                  (equivalent to Pegasus 2.6
// written for q_IB: d/dt q_IB = 1/2 q_IB (x) [0, omega_BI_B_radps]).
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

namespace adcs::plant {

using Quat = Eigen::Vector4d;  // [w x y z], scalar first

[[nodiscard]] inline Quat quatIdentity() { return Quat(1.0, 0.0, 0.0, 0.0); }

[[nodiscard]] inline Quat quatConj(const Quat& q) { return Quat(q[0], -q[1], -q[2], -q[3]); }

// Hamilton product a (x) b.
[[nodiscard]] inline Quat quatMultiply(const Quat& a, const Quat& b) {
  return Quat(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

[[nodiscard]] inline Quat quatNormalized(const Quat& q) {
  Quat n = q / q.norm();
  return n[0] < 0.0 ? Quat(-n) : n;  // keep the scalar part non-negative (same rotation)
}

// Rotation matrix R(q) with R(q) v = q (x) [0 v] (x) conj(q). For q_BI this is dcm_BI.
[[nodiscard]] inline Eigen::Matrix3d dcmFromQuat(const Quat& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y);
  return r;
}

// x_B = q_BI * x_I (frame transformation of components).
[[nodiscard]] inline Eigen::Vector3d rotate(const Quat& q, const Eigen::Vector3d& v) {
  return dcmFromQuat(q) * v;
}

// Quaternion of a rotation by angle_rad about the unit axis (right hand). As q_BI: B is I turned by
// +angle about the axis, so components of a fixed inertial vector turn by -angle.
[[nodiscard]] inline Quat quatFromAxisAngle(const Eigen::Vector3d& axis, double angle_rad) {
  const Eigen::Vector3d a = axis.normalized();
  const double s = std::sin(0.5 * angle_rad);
  return Quat(std::cos(0.5 * angle_rad), a.x() * s, a.y() * s, a.z() * s);
}

// d/dt q_BI for the body rate omega_BI_B_radps (see the header comment).
[[nodiscard]] inline Quat quatDerivative(const Quat& q_BI, const Eigen::Vector3d& omega_BI_B_radps) {
  const Quat w(0.0, omega_BI_B_radps.x(), omega_BI_B_radps.y(), omega_BI_B_radps.z());
  return -0.5 * quatMultiply(w, q_BI);
}

[[nodiscard]] inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace adcs::plant
