#pragma once
// Physical constants used by adcs::astro. SI units unless the name says otherwise.
namespace adcs::astro {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

inline constexpr double kSecondsPerDay = 86400.0;
inline constexpr double kJulianDateJ2000 = 2451545.0;  // 2000-01-01 12:00 TT
inline constexpr double kDaysPerJulianCentury = 36525.0;

/// Astronomical unit [m] (IAU 2012 resolution B2).
inline constexpr double kAstronomicalUnit = 149597870700.0;

/// WGS-84 ellipsoid (NIMA TR8350.2): equatorial radius [m] and flattening.
inline constexpr double kWgs84EquatorialRadius = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

/// Earth rotation rate [rad/s] used by the JNANAM design document ("Transformation matrices",
/// ECI to ECEF: omega = 7.29211586e-5 rad/s) and for the TEME -> pseudo-Earth-fixed velocity term
/// (Vallado: 7.292115e-5 rad/s, IERS value 7.292115146706979e-5 for the LOD-free frame).
inline constexpr double kEarthRotationRate = 7.292115146706979e-5;

/// Radii used by the shadow models (Vallado, Fundamentals of Astrodynamics, 4th ed., sec. 5.3):
/// Earth equatorial radius 6378.137 km and Sun radius 696000 km.
inline constexpr double kEarthRadiusShadow = 6378137.0;
inline constexpr double kSunRadius = 696000.0e3;

/// IGRF reference radius [m] (IAGA: a = 6371.2 km).
inline constexpr double kIgrfReferenceRadius = 6371200.0;

}  // namespace adcs::astro
