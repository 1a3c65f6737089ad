#pragma once
// Sun position, JNANAM design document "On-board ephemeris", Algorithm 1 (Vallado's low-precision
// sun, Fundamentals of Astrodynamics, Alg. 29). The result is in MEAN-OF-DATE equatorial axes (MOD):
// within about 0.01 deg of TEME (the SGP4 frame; TEME and MOD differ by nutation only, < 20 arcsec),
// but up to 0.42 deg from J2000/GCRS axes (precession since 2000). The algorithm itself is good to
// about 0.01 deg (Vallado).
// Note: Algorithm 1 line 8 in the seed prints the y component as r cos(lambda); the algorithm (and
// Vallado) has y = r cos(eps) sin(lambda), z = r sin(eps) sin(lambda). We implement the latter.
#include <Eigen/Core>

#include "adcs/astro/error.hpp"
#include "adcs/astro/time.hpp"

namespace adcs::astro {

struct SunPosition {
  Eigen::Vector3d unit_MOD;        // unit vector Earth -> Sun, mean-of-date equator and equinox
  double distance_au{0.0};         // Earth-Sun distance [AU]
  double distance_m{0.0};          // [m]
  double eclipticLongitude_rad{0.0};
  double obliquity_rad{0.0};
  double rightAscension_rad{0.0};  // Algorithm 1 line 9, in [0, 2pi)
  double declination_rad{0.0};     // Algorithm 1 line 10
  [[nodiscard]] Eigen::Vector3d position_MOD() const { return unit_MOD * distance_m; }  // [m]
};

/// Algorithm 1 at a UT1 date (T_TDB ~ T_UT1 as the algorithm states). Errors: NotFinite ("jdUt1"),
/// OutOfRange ("jdUt1") outside years 1900..2100.
Result<SunPosition> sunPositionMod(const JulianDate& jdUt1);

}  // namespace adcs::astro
