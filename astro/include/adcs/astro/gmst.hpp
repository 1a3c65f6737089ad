#pragma once
// Greenwich mean sidereal time, IAU-82 (Vallado's gstime), the rotation angle between TEME and the
// pseudo-Earth-fixed frame. This is NOT the Earth rotation angle (they differ by 0.26-0.38 deg).
#include "adcs/astro/error.hpp"
#include "adcs/astro/time.hpp"

namespace adcs::astro {

/// GMST [rad] in [0, 2pi) at a UT1 Julian date given as one number (Vallado gstime(jdut1)).
double gmstRad(double jdUt1) noexcept;

/// GMST [rad] in [0, 2pi) at a split UT1 Julian date. NotFinite ("jdUt1") for NaN input.
Result<double> gmst(const JulianDate& jdUt1);

}  // namespace adcs::astro
