#include "adcs/plant/disturbances.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::plant {

BoxSurfaces boxSurfaces(const Geometry& g) {
  const Eigen::Vector3d c = g.geometricCentreFromCom_B_m();
  const Eigen::Vector3d& s = g.size_m;
  BoxSurfaces faces;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int k = 0; k < 2; ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      Surface& f = faces[static_cast<std::size_t>(2 * axis + k)];
      f.normal_B = Eigen::Vector3d::Zero();
      f.normal_B[axis] = sign;
      f.centreFromCom_B_m = c + 0.5 * s[axis] * f.normal_B;
      f.area_m2 = s[u] * s[v];
    }
  }
  return faces;
}

Eigen::Vector3d gravityGradientTorque(double mu, const Eigen::Vector3d& nadir_B, double radius_m,
                                      const Eigen::Matrix3d& inertia_B_kgm2) {
  const double omega0Sq = mu / (radius_m * radius_m * radius_m);  // eq. 57 squared
  return 3.0 * omega0Sq * nadir_B.cross(inertia_B_kgm2 * nadir_B);
}

Eigen::Vector3d aerodynamicTorque(const BoxSurfaces& faces, double density, double cd, const Eigen::Vector3d& v_B) {
  const double speed = v_B.norm();
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  if (!(speed > 0.0)) return tau;
  const Eigen::Vector3d vHat = v_B / speed;
  for (const Surface& f : faces) {
    const double cosTheta = f.normal_B.dot(vHat);  // face looks into the flow
    if (cosTheta <= 0.0) continue;
    const Eigen::Vector3d force = -0.5 * density * cd * speed * v_B * f.area_m2 * cosTheta;  // eq. 2.24
    tau += f.centreFromCom_B_m.cross(force);                                                   // eq. 2.25
  }
  return tau;
}

Eigen::Vector3d solarPressureTorque(const BoxSurfaces& faces, double pressure, double q, const Eigen::Vector3d& sunDir_B,
                                    double sunFraction) {
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  if (!(sunFraction > 0.0)) return tau;
  for (const Surface& f : faces) {
    const double cosI = f.normal_B.dot(sunDir_B);
    if (cosI <= 0.0) continue;
    tau += pressure * f.area_m2 * (1.0 + q) * cosI * sunDir_B.cross(f.centreFromCom_B_m);  // eq. 60
  }
  return sunFraction * tau;
}

ResidualDipole::ResidualDipole(const DisturbanceParams& p, std::uint64_t seed)
    : mConst_(p.residualDipoleConst_B_Am2),
      bound_(p.residualDipoleConst_B_Am2.cwiseAbs() / 9.0 * p.residualDipoleVarFraction),
      tau_s_(p.residualDipoleVarTimeConstant_s),
      rng_(seed, RngStream::ResidualDipole) {
  for (int i = 0; i < 3; ++i) mVar_[i] = std::clamp(bound_[i] / 3.0 * rng_.normal(), -bound_[i], bound_[i]);
}

void ResidualDipole::advance(double dt_s) {
  const double phi = std::exp(-dt_s / tau_s_);
  const double drive = std::sqrt(std::max(0.0, 1.0 - phi * phi));
  for (int i = 0; i < 3; ++i) {
    const double sigma = bound_[i] / 3.0;
    mVar_[i] = std::clamp(phi * mVar_[i] + sigma * drive * rng_.normal(), -bound_[i], bound_[i]);
  }
}

TorqueNoise::TorqueNoise(const DisturbanceParams& p, std::uint64_t seed)
    : sigma_(std::sqrt(p.torqueNoisePsd_N2m2_Hz / p.torqueNoiseSampleTime_s)),
      sample_ns_(static_cast<std::int64_t>(std::llround(p.torqueNoiseSampleTime_s * 1e9))),
      rng_(seed, RngStream::TorqueNoise) {}

const Eigen::Vector3d& TorqueNoise::at(std::int64_t t_ns) {
  const std::int64_t k = t_ns / sample_ns_;
  while (index_ < k) {  // draw every grid sample in order, even the ones a long step skips
    value_ = sigma_ * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal());
    ++index_;
  }
  return value_;
}

}  // namespace adcs::plant
