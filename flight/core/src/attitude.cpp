#include "adcs/flight/attitude.hpp"

#include <algorithm>

namespace adcs::flight {

Quat fromDcm(const Mat3& m) noexcept {
  // Shepperd: pick the largest of 4 w^2, 4 x^2, 4 y^2, 4 z^2 for numerical safety.
  const double tr = m.trace();
  Quat q;
  if (tr >= m(0, 0) && tr >= m(1, 1) && tr >= m(2, 2)) {
    const double s = std::sqrt(1.0 + tr) * 2.0;  // 4 w
    q = {0.25 * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s};
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    const double s = std::sqrt(std::max(0.0, 1.0 + m(0, 0) - m(1, 1) - m(2, 2))) * 2.0;  // 4 x
    q = {(m(2, 1) - m(1, 2)) / s, 0.25 * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s};
  } else if (m(1, 1) >= m(2, 2)) {
    const double s = std::sqrt(std::max(0.0, 1.0 + m(1, 1) - m(0, 0) - m(2, 2))) * 2.0;  // 4 y
    q = {(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, 0.25 * s, (m(1, 2) + m(2, 1)) / s};
  } else {
    const double s = std::sqrt(std::max(0.0, 1.0 + m(2, 2) - m(0, 0) - m(1, 1))) * 2.0;  // 4 z
    q = {(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, 0.25 * s};
  }
  return positiveScalar(normalized(q));
}

Quat fromRotationVector(const Vec3& phi) noexcept {
  const double angle = phi.norm();
  if (angle < 1e-8) {
    // Second-order series keeps the result unit-norm to rounding for tiny angles.
    const Vec3 h = 0.5 * phi;
    return normalized(Quat::fromScalarVector(1.0 - 0.5 * h.squaredNorm(), h));
  }
  const double half = 0.5 * angle;
  return Quat::fromScalarVector(std::cos(half), phi * (std::sin(half) / angle));
}

Vec3 toRotationVector(const Quat& qIn) noexcept {
  const Quat q = positiveScalar(normalized(qIn));
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  const double angle = 2.0 * std::atan2(s, q.w);
  return v * (angle / s);
}

double rotationAngle(const Quat& q) noexcept { return toRotationVector(q).norm(); }

}  // namespace adcs::flight
