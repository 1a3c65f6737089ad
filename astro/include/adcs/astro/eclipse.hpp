#pragma once
// Earth shadow, JNANAM design document "On-board ephemeris", Algorithm 2 (Vallado's conical
// umbra/penumbra test) plus a continuous sunlit fraction through the penumbra, and a cylindrical
// model for comparison. r and the Sun vector must be in the same inertial frame (e.g. TEME for r
// with the MOD sun: the 0.01 deg difference moves shadow boundaries by ~0.2 s in LEO).
// Choices (docs/astro.md): Earth is a sphere of radius 6378.137 km, Sun radius 696000 km; Algorithm 2
// uses the actual Earth-Sun distance |r_sun| where the seed writes "AU", which makes its boundaries
// coincide exactly with those of the disk-overlap fraction (both are the cones tangent to the two
// spheres); outside the umbra vertex (antumbra, not reachable from LEO) the state is Penumbra.
#include <Eigen/Core>

#include "adcs/astro/error.hpp"

namespace adcs::astro {

enum class ShadowState { Sunlit, Penumbra, Umbra };

/// "sunlit", "penumbra", "umbra".
const char* shadowStateName(ShadowState state) noexcept;

struct Shadow {
  ShadowState state{ShadowState::Sunlit};
  double sunFraction{1.0};  // visible fraction of the solar disk in [0, 1] (1 sunlit, 0 umbra)
};

/// Conical model: state per Algorithm 2, sunFraction = 1 - (area of the solar disk hidden by the
/// Earth disk) / (solar disk area), as seen from the satellite. r_I_m, rSun_I_m in metres, same frame.
/// Errors: NotFinite ("r_I", "rSun_I"), ZeroVector, OutOfRange ("r_I" inside the Earth,
/// "rSun_I" closer than 0.5 AU).
Result<Shadow> shadowConical(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& rSun_I_m);

/// Cylindrical model: umbra when behind the Earth (r . s < 0) and within one Earth radius of the
/// shadow axis; no penumbra. sunDirection_I need not be normalised.
Result<Shadow> shadowCylindrical(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& sunDirection_I);

}  // namespace adcs::astro
