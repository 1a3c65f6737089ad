// Earth shadow: JNANAM design document Algorithm 2 (conical umbra/penumbra), disk-overlap sunlit
// fraction, and the cylindrical model (see eclipse.hpp for the choices).
#include "adcs/astro/eclipse.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "adcs/astro/constants.hpp"

namespace adcs::astro {
namespace {

// Angle between two vectors, accurate at small and large angles.
double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Visible fraction of a disk of angular radius a (Sun) partly covered by a disk of angular radius
// b (Earth) whose centre is c away (flat-disk overlap, Montenbruck & Gill, Satellite Orbits, 3.4.2).
double visibleFraction(double a, double b, double c) noexcept {
  if (c >= a + b) return 1.0;
  if (c <= b - a) return 0.0;                  // Sun disk entirely behind the Earth
  if (c <= a - b) return 1.0 - (b * b) / (a * a);  // Earth disk inside the Sun disk (antumbra)
  // Overlap as two circular segments; half-angles by atan2 and the half chord from (a-x)(a+x) keep
  // full precision near the tangencies (acos loses ~8 digits there).
  const double x = (c * c + a * a - b * b) / (2.0 * c);  // Sun centre to the common chord
  const double y = std::sqrt(std::max(0.0, (a - x) * (a + x)));  // half chord
  const double thA = std::atan2(y, x);
  const double thB = std::atan2(y, c - x);
  const double area = a * a * (thA - std::sin(thA) * std::cos(thA)) + b * b * (thB - std::sin(thB) * std::cos(thB));
  return std::clamp(1.0 - area / (kPi * a * a), 0.0, 1.0);
}

}  // namespace

const char* shadowStateName(ShadowState state) noexcept {
  switch (state) {
    case ShadowState::Sunlit: return "sunlit";
    case ShadowState::Penumbra: return "penumbra";
    case ShadowState::Umbra: return "umbra";
  }
  return "unknown";
}

Result<Shadow> shadowConical(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& rSun_I_m) {
  if (!r_I_m.allFinite()) return makeError(ErrorCode::NotFinite, "r_I", "position has NaN or infinite components");
  if (!rSun_I_m.allFinite()) return makeError(ErrorCode::NotFinite, "rSun_I", "Sun vector has NaN or infinite components");
  const double r = r_I_m.norm();
  const double rs = rSun_I_m.norm();
  if (r == 0.0) return makeError(ErrorCode::ZeroVector, "r_I", "position of zero length");
  if (rs == 0.0) return makeError(ErrorCode::ZeroVector, "rSun_I", "Sun vector of zero length");
  const double re = kEarthRadiusShadow;
  if (r <= re) return makeError(ErrorCode::OutOfRange, "r_I", "position inside the Earth");
  if (rs < 0.5 * kAstronomicalUnit) {
    return makeError(ErrorCode::OutOfRange, "rSun_I", "Sun vector shorter than 0.5 AU (pass metres, not a unit vector)");
  }

  // Algorithm 2 (lines 1-11), with |r_sun| for "AU".
  const double x1 = re * rs / (kSunRadius + re);
  const double alpha1 = kPi - std::acos(re / x1) - std::acos(re / r);
  const double x2 = re * rs / (kSunRadius - re);
  const double alpha2 = std::acos(re / x2) - std::acos(re / r);
  const double alpha = kPi - angleBetween(rSun_I_m, r_I_m);

  Shadow out;
  if (alpha < alpha2) {
    out.state = ShadowState::Umbra;
    out.sunFraction = 0.0;
    return out;
  }
  if (alpha < alpha1) {
    out.state = ShadowState::Penumbra;
    const Eigen::Vector3d toSun = rSun_I_m - r_I_m;
    const double a = std::asin(std::min(1.0, kSunRadius / toSun.norm()));  // Sun angular radius
    const double b = std::asin(re / r);                                     // Earth angular radius
    const double c = angleBetween(toSun, -r_I_m);                             // centre separation
    out.sunFraction = visibleFraction(a, b, c);
    return out;
  }
  out.state = ShadowState::Sunlit;
  out.sunFraction = 1.0;
  return out;
}

Result<Shadow> shadowCylindrical(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& sunDirection_I) {
  if (!r_I_m.allFinite()) return makeError(ErrorCode::NotFinite, "r_I", "position has NaN or infinite components");
  if (!sunDirection_I.allFinite()) {
    return makeError(ErrorCode::NotFinite, "sunDirection_I", "Sun direction has NaN or infinite components");
  }
  const double sn = sunDirection_I.norm();
  if (r_I_m.norm() == 0.0) return makeError(ErrorCode::ZeroVector, "r_I", "position of zero length");
  if (sn == 0.0) return makeError(ErrorCode::ZeroVector, "sunDirection_I", "Sun direction of zero length");
  if (r_I_m.norm() <= kEarthRadiusShadow) return makeError(ErrorCode::OutOfRange, "r_I", "position inside the Earth");
  const Eigen::Vector3d s = sunDirection_I / sn;
  const double along = r_I_m.dot(s);
  Shadow out;
  if (along < 0.0 && (r_I_m - along * s).norm() < kEarthRadiusShadow) {
    out.state = ShadowState::Umbra;
    out.sunFraction = 0.0;
  }
  return out;
}

}  // namespace adcs::astro
