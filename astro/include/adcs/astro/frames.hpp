#pragma once
// Reference frames and rotations (JNANAM design document "Reference Frames", "Transformation
// matrices"). Naming: dcm_BA maps components in A to components in B (v_B = dcm_BA * v_A).
// Frames: I = TEME (the SGP4 output frame, "ECI" in the seeds), E = pseudo-Earth-fixed (ECEF with polar
// motion ignored: the error is the polar motion itself, |xp|,|yp| < 0.5 arcsec, about 10-15 m at the
// surface, documented in docs/astro.md), N = local north-east-down.
#include <Eigen/Core>

#include "adcs/astro/error.hpp"

namespace adcs::astro {

/// dcm_EI = R3(gmst): TEME -> pseudo-Earth-fixed (JNANAM "ECI to ECEF", with theta_GST = GMST IAU-82).
Eigen::Matrix3d dcmEcefFromTeme(double gmst_rad) noexcept;

/// Position TEME -> ECEF [m].
Eigen::Vector3d ecefFromTemePosition(const Eigen::Vector3d& r_I_m, double gmst_rad) noexcept;
/// Velocity TEME -> ECEF [m/s], including -omega_E x r_E_m (Earth rotation rate kEarthRotationRate).
Eigen::Vector3d ecefFromTemeVelocity(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& v_I_mps,
                                     double gmst_rad) noexcept;
/// Position ECEF -> TEME [m].
Eigen::Vector3d temeFromEcefPosition(const Eigen::Vector3d& r_E_m, double gmst_rad) noexcept;
/// Velocity ECEF -> TEME [m/s], including +omega_E x r.
Eigen::Vector3d temeFromEcefVelocity(const Eigen::Vector3d& r_E_m, const Eigen::Vector3d& v_E_mps,
                                     double gmst_rad) noexcept;

/// WGS-84 geodetic coordinates: latitude and longitude [rad], height above the ellipsoid [m].
struct Geodetic {
  double latitude_rad{0.0};   // geodetic latitude, [-pi/2, pi/2]
  double longitude_rad{0.0};  // east longitude, (-pi, pi]
  double height_m{0.0};     // [m]
};

/// Geocentric spherical coordinates.
struct Geocentric {
  double radius_m{0.0};     // [m]
  double latitude_rad{0.0};   // geocentric latitude [rad]
  double longitude_rad{0.0};  // east longitude [rad]
};

/// ECEF [m] -> WGS-84 geodetic (Bowring/Heikkinen closed form, < 1 mm). Errors: NotFinite ("r_E"),
/// ZeroVector ("r_E") for |r| < 1 m.
Result<Geodetic> geodeticFromEcef(const Eigen::Vector3d& r_E_m);
/// WGS-84 geodetic -> ECEF [m]. Errors: NotFinite, OutOfRange ("latitude" outside [-pi/2, pi/2]).
Result<Eigen::Vector3d> ecefFromGeodetic(const Geodetic& g);

/// ECEF -> geocentric spherical. Errors: NotFinite, ZeroVector ("r_E").
Result<Geocentric> geocentricFromEcef(const Eigen::Vector3d& r_E_m);
/// Geocentric spherical -> ECEF [m].
Eigen::Vector3d ecefFromGeocentric(const Geocentric& g) noexcept;

/// dcm_NE: ECEF -> local NED at (latitude, longitude) [rad]. Geodetic latitude gives the geodetic
/// NED (down along the ellipsoid normal); geocentric latitude gives the geocentric NED (down to the
/// Earth's centre). JNANAM "NED to ECEF": R_NE there is this matrix's transpose, dcm_EN.
Eigen::Matrix3d dcmNedFromEcef(double latitude_rad, double longitude_rad) noexcept;
/// dcm_EN = dcm_NE^T.
Eigen::Matrix3d dcmEcefFromNed(double latitude_rad, double longitude_rad) noexcept;

/// Elementary rotations (frame rotations, passive): R1, R3 as in Vallado.
Eigen::Matrix3d rotationX(double angle_rad) noexcept;
Eigen::Matrix3d rotationZ(double angle_rad) noexcept;

}  // namespace adcs::astro
