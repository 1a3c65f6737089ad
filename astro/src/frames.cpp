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

Eigen::Vector3d ecefFromTemePosition(const Eigen::Vector3d& r_I_m, double gmst_rad) noexcept {
  return dcmEcefFromTeme(gmst_rad) * r_I_m;
}

Eigen::Vector3d ecefFromTemeVelocity(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& v_I_mps,
                                     double gmst_rad) noexcept {
  const Eigen::Matrix3d dcm = dcmEcefFromTeme(gmst_rad);
  const Eigen::Vector3d r_E_m = dcm * r_I_m;
  const Eigen::Vector3d omega_E(0.0, 0.0, kEarthRotationRate);
  return dcm * v_I_mps - omega_E.cross(r_E_m);
}

Eigen::Vector3d temeFromEcefPosition(const Eigen::Vector3d& r_E_m, double gmst_rad) noexcept {
  return dcmEcefFromTeme(gmst_rad).transpose() * r_E_m;
}

Eigen::Vector3d temeFromEcefVelocity(const Eigen::Vector3d& r_E_m, const Eigen::Vector3d& v_E_mps,
                                     double gmst_rad) noexcept {
  const Eigen::Vector3d omega_E(0.0, 0.0, kEarthRotationRate);
  return dcmEcefFromTeme(gmst_rad).transpose() * (v_E_mps + omega_E.cross(r_E_m));
}

Result<Geodetic> geodeticFromEcef(const Eigen::Vector3d& r_E_m) {
  if (!finite3(r_E_m)) return makeError(ErrorCode::NotFinite, "r_E", "position has NaN or infinite components");
  if (r_E_m.norm() < 1.0) return makeError(ErrorCode::ZeroVector, "r_E", "position within 1 m of the Earth's centre");
  const double a = kWgs84EquatorialRadius;
  const double p = std::hypot(r_E_m.x(), r_E_m.y());
  Geodetic g;
  g.longitude_rad = std::atan2(r_E_m.y(), r_E_m.x());
  // Fixed-point iteration on latitude; the error shrinks by ~e^2 per pass (< 1e-15 rad after 6).
  double lat = std::atan2(r_E_m.z(), p * (1.0 - kE2));
  for (int i = 0; i < 6; ++i) {
    const double s = std::sin(lat);
    const double n = a / std::sqrt(1.0 - kE2 * s * s);
    lat = std::atan2(r_E_m.z() + kE2 * n * s, p);
  }
  const double s = std::sin(lat);
  const double c = std::cos(lat);
  g.latitude_rad = lat;
  // Height valid at any latitude (no division by cos lat).
  g.height_m = p * c + r_E_m.z() * s - a * std::sqrt(1.0 - kE2 * s * s);
  return g;
}

Result<Eigen::Vector3d> ecefFromGeodetic(const Geodetic& g) {
  if (!std::isfinite(g.latitude_rad) || !std::isfinite(g.longitude_rad) || !std::isfinite(g.height_m)) {
    return makeError(ErrorCode::NotFinite, "geodetic", "latitude, longitude or height is NaN or infinite");
  }
  if (std::fabs(g.latitude_rad) > kPi / 2.0 + 1e-12) {
    return makeError(ErrorCode::OutOfRange, "latitude", "geodetic latitude outside [-pi/2, pi/2]");
  }
  const double s = std::sin(g.latitude_rad);
  const double c = std::cos(g.latitude_rad);
  const double n = kWgs84EquatorialRadius / std::sqrt(1.0 - kE2 * s * s);
  return Eigen::Vector3d((n + g.height_m) * c * std::cos(g.longitude_rad), (n + g.height_m) * c * std::sin(g.longitude_rad),
                         (n * (1.0 - kE2) + g.height_m) * s);
}

Result<Geocentric> geocentricFromEcef(const Eigen::Vector3d& r_E_m) {
  if (!finite3(r_E_m)) return makeError(ErrorCode::NotFinite, "r_E", "position has NaN or infinite components");
  const double r = r_E_m.norm();
  if (r < 1.0) return makeError(ErrorCode::ZeroVector, "r_E", "position within 1 m of the Earth's centre");
  return Geocentric{r, std::atan2(r_E_m.z(), std::hypot(r_E_m.x(), r_E_m.y())), std::atan2(r_E_m.y(), r_E_m.x())};
}

Eigen::Vector3d ecefFromGeocentric(const Geocentric& g) noexcept {
  const double c = std::cos(g.latitude_rad);
  return Eigen::Vector3d(g.radius_m * c * std::cos(g.longitude_rad), g.radius_m * c * std::sin(g.longitude_rad),
                         g.radius_m * std::sin(g.latitude_rad));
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
