// JNANAM design document "On-board ephemeris", Algorithm 1 (Vallado low-precision sun).
#include "adcs/astro/sun.hpp"

#include <cmath>

#include "adcs/astro/constants.hpp"

namespace adcs::astro {

Result<SunPosition> sunPositionMod(const JulianDate& jdUt1) {
  if (!std::isfinite(jdUt1.day) || !std::isfinite(jdUt1.fraction)) {
    return makeError(ErrorCode::NotFinite, "jdUt1", "date is NaN or infinite");
  }
  const double t = julianCenturiesSinceJ2000(jdUt1);  // line 1: T_UT1 (line 3: T_TDB ~ T_UT1)
  if (t < -1.0 || t > 1.0) return makeError(ErrorCode::OutOfRange, "jdUt1", "date outside years 1900..2100");
  const double lambdaM = std::fmod(280.460 + 36000.771 * t, 360.0) * kDegToRad;   // line 2
  const double m = std::fmod(357.5291092 + 35999.05034 * t, 360.0) * kDegToRad;   // line 4
  const double sinM = std::sin(m);
  const double cosM = std::cos(m);
  const double sin2M = 2.0 * sinM * cosM;
  const double cos2M = cosM * cosM - sinM * sinM;
  const double lambda = lambdaM + (1.914666471 * sinM + 0.019994643 * sin2M) * kDegToRad;  // line 5
  const double rAu = 1.000140612 - 0.016708617 * cosM - 0.000139589 * cos2M;           // line 6
  const double eps = (23.439291 - 0.0130042 * t) * kDegToRad;                          // line 7
  const double sl = std::sin(lambda);
  const double cl = std::cos(lambda);
  const double se = std::sin(eps);
  const double ce = std::cos(eps);
  SunPosition s;
  // line 8 (with the y component r cos(eps) sin(lambda) of Vallado's algorithm)
  s.unit_MOD = Eigen::Vector3d(cl, ce * sl, se * sl);
  s.distance_au = rAu;
  s.distance_m = rAu * kAstronomicalUnit;
  s.eclipticLongitude_rad = lambda;
  s.obliquity_rad = eps;
  double ra = std::atan2(ce * sl, cl);  // line 9, quadrant-safe
  if (ra < 0.0) ra += kTwoPi;
  s.rightAscension_rad = ra;
  s.declination_rad = std::asin(se * sl);  // line 10
  return s;
}

}  // namespace adcs::astro
