#pragma once
// Orbit (local-vertical) frames and their rotation from the inertial frame.
//   JNANAM design document, "Reference Frames/Orbit Frame" and "Transformation matrices/ECI to Orbit":
//     X towards nadir, Z along velocity, Y completing (Y = Z x X = orbit normal r x v).
//   Pegasus thesis sec. 2.2, eq. (2.17a-b): R_OI = (R_z(Omega) R_x(i) R_z(nu) R_B)^T with
//     R_B = [0 0 -1; 1 0 0; 0 -1 0]: x along flight, y = -(orbit normal), z towards nadir.
// "Along velocity" is realised as the in-plane direction perpendicular to the radius (h x r), which
// equals the velocity direction for a circular orbit and differs from it by the flight-path angle
// (< e rad) otherwise; this keeps the frame exactly orthonormal with an exact nadir axis.
// The angular rate is the two-body value |r x v| / |r|^2 about the orbit normal (the in-plane
// perturbation rate r (a . h_hat) / |h| is neglected, ~1e-3 of it for J2; docs/astro.md).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "adcs/astro/error.hpp"

namespace adcs::astro {

enum class OrbitConvention { Jnanam, Pegasus };

struct OrbitFrame {
  Eigen::Matrix3d dcm_OI;       // x_O = dcm_OI * x_I
  Eigen::Quaterniond q_OI;      // same rotation, Hamilton, x_O = q_OI * x_I
  Eigen::Vector3d omega_OI_O_radps;   // angular velocity of O relative to I, components in O [rad/s]
};

/// Orbit frame from an inertial state (r_I_m [m], v_I_mps [m/s], any inertial frame; the result is relative
/// to that frame). Errors: NotFinite ("r_I"/"v_I"), ZeroVector ("r_I", "v_I"), OutOfRange ("v_I") when
/// r and v are parallel (no orbit plane).
Result<OrbitFrame> orbitFrame(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& v_I_mps,
                              OrbitConvention convention);

/// dcm_OI from orbital angles, as the seeds write it: right ascension of the ascending node raan,
/// inclination incl, argument of latitude u (perigee argument + anomaly) [rad].
/// JNANAM: rows of the 3-1-3 matrix re-ordered [-row1; row3; row2]. Pegasus: eq. (2.17a) with u = nu.
Eigen::Matrix3d dcmOrbitFromElements(double raan_rad, double incl_rad, double argLatitude_rad,
                                     OrbitConvention convention) noexcept;

}  // namespace adcs::astro
