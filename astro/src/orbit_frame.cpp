// Orbit frames: JNANAM design document ("Orbit Frame", "ECI to Orbit") and Pegasus thesis
// eq. (2.17a-c). See orbit_frame.hpp for the conventions.
#include "adcs/astro/orbit_frame.hpp"

#include <cmath>

namespace adcs::astro {

Result<OrbitFrame> orbitFrame(const Eigen::Vector3d& r_I_m, const Eigen::Vector3d& v_I_mps, OrbitConvention convention) {
  if (!r_I_m.allFinite()) return makeError(ErrorCode::NotFinite, "r_I", "position has NaN or infinite components");
  if (!v_I_mps.allFinite()) return makeError(ErrorCode::NotFinite, "v_I", "velocity has NaN or infinite components");
  const double r = r_I_m.norm();
  if (r < 1.0) return makeError(ErrorCode::ZeroVector, "r_I", "position of zero length");
  if (v_I_mps.norm() < 1e-6) return makeError(ErrorCode::ZeroVector, "v_I", "velocity of zero length");
  const Eigen::Vector3d h = r_I_m.cross(v_I_mps);
  const double hn = h.norm();
  if (hn < 1e-9 * r * v_I_mps.norm()) {
    return makeError(ErrorCode::OutOfRange, "v_I", "velocity parallel to position: no orbit plane");
  }
  const Eigen::Vector3d rHat = r_I_m / r;
  const Eigen::Vector3d hHat = h / hn;
  const Eigen::Vector3d tHat = hHat.cross(rHat);  // in-plane, perpendicular to r, along the motion
  const double rate = hn / (r * r);               // two-body orbit angular rate [rad/s]

  OrbitFrame f;
  if (convention == OrbitConvention::Jnanam) {
    // X nadir, Y = orbit normal, Z along velocity (rows re-ordered [-R1; R3; R2] in the seed).
    f.dcm_OI.row(0) = -rHat.transpose();
    f.dcm_OI.row(1) = hHat.transpose();
    f.dcm_OI.row(2) = tHat.transpose();
    f.omega_OI_O_radps = Eigen::Vector3d(0.0, rate, 0.0);
  } else {
    // Pegasus (2.17b): x along flight, y = -orbit normal, z nadir.
    f.dcm_OI.row(0) = tHat.transpose();
    f.dcm_OI.row(1) = -hHat.transpose();
    f.dcm_OI.row(2) = -rHat.transpose();
    f.omega_OI_O_radps = Eigen::Vector3d(0.0, -rate, 0.0);
  }
  f.q_OI = Eigen::Quaterniond(f.dcm_OI);
  f.q_OI.normalize();
  if (f.q_OI.w() < 0.0) f.q_OI.coeffs() *= -1.0;  // scalar part >= 0
  return f;
}

Eigen::Matrix3d dcmOrbitFromElements(double raan, double incl, double u, OrbitConvention convention) noexcept {
  // Rows of the 3-1-3 matrix R3(u) R1(i) R3(raan): radial, transverse, orbit normal (JNANAM R_IO).
  const double cO = std::cos(raan);
  const double sO = std::sin(raan);
  const double ci = std::cos(incl);
  const double si = std::sin(incl);
  const double cu = std::cos(u);
  const double su = std::sin(u);
  const Eigen::RowVector3d radial(cO * cu - sO * ci * su, sO * cu + cO * ci * su, si * su);
  const Eigen::RowVector3d transverse(-cO * su - sO * ci * cu, -sO * su + cO * ci * cu, si * cu);
  const Eigen::RowVector3d normal(sO * si, -cO * si, ci);
  Eigen::Matrix3d m;
  if (convention == OrbitConvention::Jnanam) {
    m.row(0) = -radial;
    m.row(1) = normal;
    m.row(2) = transverse;
  } else {
    m.row(0) = transverse;
    m.row(1) = -normal;
    m.row(2) = -radial;
  }
  return m;
}

}  // namespace adcs::astro
