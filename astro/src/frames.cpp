// Frame rotations (JNANAM design document "Transformation matrices"; Vallado, Fundamentals of
// Astrodynamics, sec. 3.7 for TEME -> PEF by GMST with polar motion neglected).
#include "adcs/astro/frames.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "adcs/astro/constants.hpp"

namespace adcs::astro {
namespace {
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
constexpr double kE2 = kWgs84Flattening * (2.0 - kWgs84Flattening);  // first eccentricity squared
}  // namespace

Eigen::Matrix3d rotationX(double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d m;
  m << 1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c;
  return m;
}

Eigen::Matrix3d rotationZ(double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

// JNANAM "ECI to ECEF": R = [cos th, sin th, 0; -sin th, cos th, 0; 0 0 1], th = GMST.
Eigen::Matrix3d dcmEcefFromTeme(double gmst_rad) noexcept { return rotationZ(gmst_rad); }

Eigen::Vector3d ecefFromTemePosition(const Eigen::Vector3d& r_I, double gmst_rad) noexcept {
  return dcmEcefFromTeme(gmst_rad) * r_I;
}

Eigen::Vector3d ecefFromTemeVelocity(const Eigen::Vector3d& r_I, const Eigen::Vector3d& v_I,
                                     double gmst_rad) noexcept {
  const Eigen::Matrix3d dcm = dcmEcefFromTeme(gmst_rad);
  const Eigen::Vector3d r_E = dcm * r_I;
  const Eigen::Vector3d omega_E(0.0, 0.0, kEarthRotationRate);
  return dcm * v_I - omega_E.cross(r_E);
}

Eigen::Vector3d temeFromEcefPosition(const Eigen::Vector3d& r_E, double gmst_rad) noexcept {
  return dcmEcefFromTeme(gmst_rad).transpose() * r_E;
}

Eigen::Vector3d temeFromEcefVelocity(const Eigen::Vector3d& r_E, const Eigen::Vector3d& v_E,
                                     double gmst_rad) noexcept {
  const Eigen::Vector3d omega_E(0.0, 0.0, kEarthRotationRate);
  return dcmEcefFromTeme(gmst_rad).transpose() * (v_E + omega_E.cross(r_E));
}

Result<Geodetic> geodeticFromEcef(const Eigen::Vector3d& r_E) {
  if (!finite3(r_E)) return makeError(ErrorCode::NotFinite, "r_E", "position has NaN or infinite components");
  if (r_E.norm() < 1.0) return makeError(ErrorCode::ZeroVector, "r_E", "position within 1 m of the Earth's centre");
  const double a = kWgs84EquatorialRadius;
  const double p = std::hypot(r_E.x(), r_E.y());
  Geodetic g;
  g.longitude = std::atan2(r_E.y(), r_E.x());
  // Fixed-point iteration on latitude; the error shrinks by ~e^2 per pass (< 1e-15 rad after 6).
  double lat = std::atan2(r_E.z(), p * (1.0 - kE2));
  for (int i = 0; i < 6; ++i) {
    const double s = std::sin(lat);
    const double n = a / std::sqrt(1.0 - kE2 * s * s);
    lat = std::atan2(r_E.z() + kE2 * n * s, p);
  }
  const double s = std::sin(lat);
  const double c = std::cos(lat);
  g.latitude = lat;
  // Height valid at any latitude (no division by cos lat).
  g.height = p * c + r_E.z() * s - a * std::sqrt(1.0 - kE2 * s * s);
  return g;
}

Result<Eigen::Vector3d> ecefFromGeodetic(const Geodetic& g) {
  if (!std::isfinite(g.latitude) || !std::isfinite(g.longitude) || !std::isfinite(g.height)) {
    return makeError(ErrorCode::NotFinite, "geodetic", "latitude, longitude or height is NaN or infinite");
  }
  if (std::fabs(g.latitude) > kPi / 2.0 + 1e-12) {
    return makeError(ErrorCode::OutOfRange, "latitude", "geodetic latitude outside [-pi/2, pi/2]");
  }
  const double s = std::sin(g.latitude);
  const double c = std::cos(g.latitude);
  const double n = kWgs84EquatorialRadius / std::sqrt(1.0 - kE2 * s * s);
  return Eigen::Vector3d((n + g.height) * c * std::cos(g.longitude), (n + g.height) * c * std::sin(g.longitude),
                         (n * (1.0 - kE2) + g.height) * s);
}

Result<Geocentric> geocentricFromEcef(const Eigen::Vector3d& r_E) {
  if (!finite3(r_E)) return makeError(ErrorCode::NotFinite, "r_E", "position has NaN or infinite components");
  const double r = r_E.norm();
  if (r < 1.0) return makeError(ErrorCode::ZeroVector, "r_E", "position within 1 m of the Earth's centre");
  return Geocentric{r, std::atan2(r_E.z(), std::hypot(r_E.x(), r_E.y())), std::atan2(r_E.y(), r_E.x())};
}

Eigen::Vector3d ecefFromGeocentric(const Geocentric& g) noexcept {
  const double c = std::cos(g.latitude);
  return Eigen::Vector3d(g.radius * c * std::cos(g.longitude), g.radius * c * std::sin(g.longitude),
                         g.radius * std::sin(g.latitude));
}

// Rows: north, east, down unit vectors in ECEF. The JNANAM "NED to ECEF" matrix R_NE has these as
// its columns (it maps NED to ECEF, i.e. it is dcm_EN); the seed's text swaps the names of latitude
// and longitude, its matrix uses phi as latitude and lambda as longitude as we do.
Eigen::Matrix3d dcmNedFromEcef(double lat, double lon) noexcept {
  const double sp = std::sin(lat);
  const double cp = std::cos(lat);
  const double sl = std::sin(lon);
  const double cl = std::cos(lon);
  Eigen::Matrix3d m;
  m << -sp * cl, -sp * sl, cp,  //
      -sl, cl, 0.0,             //
      -cp * cl, -cp * sl, -sp;
  return m;
}

Eigen::Matrix3d dcmEcefFromNed(double lat, double lon) noexcept { return dcmNedFromEcef(lat, lon).transpose(); }

}  // namespace adcs::astro
