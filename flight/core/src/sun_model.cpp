#include "adcs/flight/sun_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "adcs/flight/sensor_processing.hpp"

namespace adcs::flight {
namespace {
// Earth radius of the JNANAM Variables Table (Re), for the albedo irradiance factor (Re / r)^2.
constexpr double kEarthRadiusAlbedo_m = 6371200.0;
// Below this norm the faces' combination has no direction (a numerical guard, not a tuning value).
constexpr double kMinCombinationNorm = 1e-6;

using Mat63 = Eigen::Matrix<double, 6, 3>;

// d(face combination)/d(dtheta) per axis from the face currents and their derivatives.
Mat3 combinationJacobian(const std::array<double, 6>& c, const Mat63& dc, SunVectorMethod method) noexcept {
  Mat3 du = Mat3::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    const auto ip = static_cast<Eigen::Index>(2 * axis), im = ip + 1;
    if (method == SunVectorMethod::OppositeFaceDifference) {
      du.row(axis) = dc.row(ip) - dc.row(im);
    } else {
      du.row(axis) = c[static_cast<std::size_t>(ip)] >= c[static_cast<std::size_t>(im)] ? Eigen::RowVector3d(dc.row(ip))
                                                                                         : Eigen::RowVector3d(-dc.row(im));
    }
  }
  return du;
}
}  // namespace

double albedoIrradianceRatio(const Vec3& sun_I, const Vec3& r_I_m, double albedoFactor) noexcept {
  const double rN = r_I_m.norm();
  const double earthRatio = kEarthRadiusAlbedo_m / rN;
  return albedoFactor * std::max(0.0, sun_I.dot(r_I_m / rN)) * earthRatio * earthRatio;
}

SunModelPrediction predictSunMeasurement(const Quat& q, const Vec3& sun_I, const Vec3& r_I_m, double albedoFactor,
                                         double fovHalfAngle_rad, SunVectorMethod method) noexcept {
  const Vec3 s_B = rotate(q, sun_I);
  const Vec3 nadir_B = rotate(q, Vec3(-r_I_m.normalized()));
  const double aEff = albedoIrradianceRatio(sun_I, r_I_m, albedoFactor);
  const double cosFov = std::cos(fovHalfAngle_rad);
  // Face currents (normalised to full sun) and their derivatives: d(n . v_B)/d(dtheta) = (v_B x n)^T.
  std::array<double, 6> c{};
  Mat63 dc = Mat63::Zero();
  const auto& normals = photodiodeNormals_B();
  for (std::size_t f = 0; f < 6; ++f) {
    const Vec3& n = normals[f];
    const double cs = n.dot(s_B), cn = n.dot(nadir_B);
    if (cs >= cosFov) {
      c[f] += cs;
      dc.row(static_cast<Eigen::Index>(f)) += s_B.cross(n).transpose();
    }
    if (cn >= cosFov) {
      c[f] += aEff * cn;
      dc.row(static_cast<Eigen::Index>(f)) += aEff * nadir_B.cross(n).transpose();
    }
  }
  const Vec3 u = combineFaces(c, method);
  const Mat3 du = combinationJacobian(c, dc, method);
  SunModelPrediction out;
  const double un = u.norm();
  if (un > kMinCombinationNorm) {
    const Vec3 h = u / un;
    out.ok = true;
    out.sun_B = h;
    out.H.block<3, 3>(0, 0) = (Mat3::Identity() - h * h.transpose()) / un * du;  // d(u/|u|) = (I - h h^T)/|u| du
  }
  return out;
}

}  // namespace adcs::flight
