#pragma once
// Gates for the coarse sun measurement at the photodiodes' field-of-view edge (issue 14 item 4; docs/flight.md
// "Sun measurement gates").
//
// Why: each face reads nothing beyond its +-60 deg field of view ("Coarse Sun Sensor" table), so the eq. 81
// vector lacks the component of every face between 60 and 90 deg from the sun, up to 30 deg of direction
// error. Measured in jnanam-commissioning at the eclipse exit of t = 21963 s: only +Y lit (32 deg from the
// sun; +Z at 62 deg, just outside), the measured vector exactly +Y, 32 deg from the truth. Two defects
// followed:
//  - the MEKF's face model (albedoEnabled) predicts +Z inside the cut whenever the knowledge error (3 deg
//    there) moves the sun across the edge, so the innovation jumps by up to 30 deg, 300 rejections in a row
//    reset the filter (t = 22005 s);
//  - the Wahba re-initialisation then took the raw +Y vector as the sun direction and came back 34 deg
//    off (AKE 25-34 deg for the next 330 s, a second reset, APE to 21 deg).
// The gates: no sun update while any face is within a margin of its edge (the model's face set could
// be wrong; not counted as a rejection), and no Wahba sample from a sun vector whose intensity shows
// that a lit face is missing (|u| / I_s = 1 only when every face with a positive cosine is inside the cut).
#include "adcs/flight/attitude.hpp"

namespace adcs::flight {

/// True when the sun direction s_B (unit) is within margin_rad of some face's field-of-view edge:
/// | angle(s_B, n_f) - fovHalfAngle | < margin for a face normal n_f (photodiodeNormals_B). margin <= 0: never.
bool sunNearFovEdge(const Vec3& s_B, double fovHalfAngle_rad, double margin_rad) noexcept;

/// The most the attitude sigma may add to the FOV-edge margin (rad). Uncapped, the gate locks itself out:
/// a skipped sun update lets sigma grow, a larger sigma widens the band around the six 60 deg edges, and at
/// sigma = 3 deg (after an eclipse, or after a Wahba initialisation at estimator.initAttitudeSigma = 0.1 rad)
/// the band m + 3 sigma = 10-19 deg covers 70-92 % of all sun directions; in Nominal the body sun direction
/// moves slowly, so the sun was not fused for 1000+ s (tests/faults TenPercentLossOnceConverged..., fault-free
/// sunlit APE 18.7 deg instead of 2.1 deg). 0.03 rad (1.7 deg: with the 0.02 rad default at most 2.9 deg,
/// 24 % of directions) still covers the 2 deg of the eclipse-exit case below (docs/flight.md).
inline constexpr double kMaxFovEdgeSigmaTerm_rad = 0.03;

/// The margin for sunNearFovEdge: the fixed margin plus 3 sigma of the filter's attitude (largest axis),
/// the sigma term capped at kMaxFovEdgeSigmaTerm_rad: an estimate that may be 3 sigma off must not decide
/// which faces are lit, but the gate must not starve the filter of the sun that brings sigma down.
double fovEdgeMargin_rad(double fixedMargin_rad, double attitudeSigmaMax_rad) noexcept;

/// True when a measured sun vector of intensity |u| / I_s (SunVectorResult::intensity) may seed Wahba:
/// intensity >= minIntensity. The missing part is at most sqrt(1 - intensity^2) of the unit sun vector,
/// so 0.97 bounds the direction error by asin(0.243) = 14 deg. minIntensity <= 0: always.
bool sunFitForWahba(double intensity, double minIntensity) noexcept;

}  // namespace adcs::flight
