// GMST IAU-82 (Vallado, Fundamentals of Astrodynamics, eq. 3-45; gstime() of AIAA 2006-6753).
#include "adcs/astro/gmst.hpp"

#include <cmath>

#include "adcs/astro/constants.hpp"

namespace adcs::astro {
namespace {
double gmstFromCenturies(double tut1) noexcept {
  double temp = -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 +
                (876600.0 * 3600.0 + 8640184.812866) * tut1 + 67310.54841;  // [s]
  temp = std::fmod(temp * kDegToRad / 240.0, kTwoPi);  // 360 deg / 86400 s = 1/240 deg/s
  if (temp < 0.0) temp += kTwoPi;
  return temp;
}
}  // namespace

double gmstRad(double jdUt1) noexcept { return gmstFromCenturies((jdUt1 - kJulianDateJ2000) / kDaysPerJulianCentury); }

Result<double> gmst(const JulianDate& jdUt1) {
  if (!std::isfinite(jdUt1.day) || !std::isfinite(jdUt1.fraction)) {
    return makeError(ErrorCode::NotFinite, "jdUt1", "date is NaN or infinite");
  }
  return gmstFromCenturies(julianCenturiesSinceJ2000(jdUt1));
}

}  // namespace adcs::astro
