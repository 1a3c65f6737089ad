#pragma once
// The sun-sensor measurement model of the attitude filter (estimator.albedoEnabled; docs/flight.md
// "Sun measurement model"): the six face currents the photodiodes would give at an attitude, combined
// like the measurement (eq. 81 or Pegasus eq. 2.38), with the analytic Jacobian. JNANAM eq. 76-81
// without noise, plus two terms the plain cosine lacks: the "Coarse Sun Sensor" table's +-60 deg field
// of view (a face beyond it reads nothing) and Earth albedo from nadir ("Albedo effect").
#include "adcs/flight/attitude.hpp"
#include "adcs/flight/mekf.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

struct SunModelPrediction {
  bool ok{false};             // false: the faces' combination vanishes (no direction to predict)
  Vec3 sun_B{Vec3::Zero()};   // h: the predicted unit sun vector
  Mat36 H{Mat36::Zero()};     // dh / d[dtheta, dbeta] in the MEKF's error convention (mekf.hpp)
};

/// Albedo irradiance of a nadir-facing plate relative to the direct sun: albedoFactor x cos(sub-satellite
/// solar zenith) x (Re / r)^2, the Lambertian-sphere far-field factor. sun_I unit, r_I_m the position.
double albedoIrradianceRatio(const Vec3& sun_I, const Vec3& r_I_m, double albedoFactor) noexcept;

/// The measurement model at attitude q_BI: sun_I unit (Earth -> Sun), r_I_m the position (TEME, m).
SunModelPrediction predictSunMeasurement(const Quat& q_BI, const Vec3& sun_I, const Vec3& r_I_m, double albedoFactor,
                                         double fovHalfAngle_rad, SunVectorMethod method) noexcept;

}  // namespace adcs::flight
