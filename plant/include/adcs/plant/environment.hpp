#pragma once
// Environment models of the plant that are not in astro/: exponential atmosphere, Earth albedo seen
// from nadir, the Pegasus circular orbit, and the astro-backed ephemeris (SGP4 or circular orbit,
// IGRF-14, sun, conical shadow) behind the Ephemeris interface of plant.hpp.
#include <cstdint>
#include <memory>

#include <Eigen/Core>
#include <tl/expected.hpp>

#include "adcs/plant/config.hpp"
#include "adcs/plant/error.hpp"
#include "adcs/plant/plant.hpp"

namespace adcs::plant {

// Exponential decaying atmosphere (Pegasus sec. 4.1 / table 4.3, "Exponential Decaying Model" of [31]):
// rho(h) = rho0 exp(-(h - h0) / H).
[[nodiscard]] double atmosphereDensity(const EnvironmentConstants& env, double altitude_m);

// Albedo irradiance arriving from nadir as a fraction of the solar constant: a * max(0, s.r_hat) *
// (Re/|r|)^2 (Lambertian Earth lit at the sub-satellite point; substitute for the Earth Albedo Toolbox +
// TOMS data of JNANAM "Albedo effect", docs/plant.md). Zero over the night side.
[[nodiscard]] double albedoFraction(const EnvironmentConstants& env, const Eigen::Vector3d& r_I_m,
                                    const Eigen::Vector3d& sunDirFromEarth_I);

// Pegasus sec. 2.2.1: r_I_m = R_z(Omega(t)) R_x(i) R_z(nu(t)) [r_O 0 0]^T with nu(t) = nu0 + 2 pi t / T_O
// (eq. 2.15a), Omega(t) = Omega0 + 2 pi t / T_trop (eq. 2.15b), T_O = 2 pi sqrt(r_O^3 / mu) (eq. 2.16; the
// thesis prints sqrt(r_O/mu), a typo). The inertial frame is taken as TEME (docs/plant.md).
struct CircularOrbitState {
  Eigen::Vector3d r_I_m;
  Eigen::Vector3d v_I_mps;
};
[[nodiscard]] CircularOrbitState circularOrbitAt(const CircularOrbit& orbit, double mu, double earthRadius_m,
                                                 double t_s);
[[nodiscard]] double circularOrbitPeriod(const CircularOrbit& orbit, double mu, double earthRadius_m);

// The default ephemeris: orbit (SGP4 for a TLE, or the circular orbit), IGRF-14 (astro builtin model),
// Vallado low-precision sun (MOD, used as TEME: < 0.01 deg), conical shadow with penumbra fraction.
[[nodiscard]] tl::expected<std::shared_ptr<const Ephemeris>, ConfigError> makeAstroEphemeris(const PlantConfig& config);

// Julian date (UTC) of the epoch; error names "epoch".
[[nodiscard]] tl::expected<double, ConfigError> epochJulianDate(const UtcEpoch& epoch);

}  // namespace adcs::plant
