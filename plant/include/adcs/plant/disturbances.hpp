#pragma once
// Environmental disturbance torques (JNANAM "Environmental models and assumptions"; Pegasus sec. 2.3.3
// and eq. 4.9). All vectors in body components about the centre of mass, SI units.
#include <array>

#include <Eigen/Core>

#include "adcs/plant/config.hpp"
#include "adcs/plant/rng.hpp"

namespace adcs::plant {

// One flat face of the body: outward normal, centre relative to the CoM, area.
struct Surface {
  Eigen::Vector3d normal_B;
  Eigen::Vector3d centreFromCom_B_m;
  double area_m2 = 0.0;
};
using BoxSurfaces = std::array<Surface, 6>;  // +X, -X, +Y, -Y, +Z, -Z

[[nodiscard]] BoxSurfaces boxSurfaces(const Geometry& geometry);

// JNANAM eq. 56-57 / Pegasus eq. 2.23: tau = 3 mu/|r|^3 n_B x (J n_B), n_B the nadir unit vector in B.
[[nodiscard]] Eigen::Vector3d gravityGradientTorque(double mu, const Eigen::Vector3d& nadir_B, double radius_m,
                                                    const Eigen::Matrix3d& inertia_B_kgm2);

// Pegasus eq. 2.24-2.25: per face f = -1/2 rho Cd |v| v A max(cos theta, 0), tau = sum r x f; each face's
// force acts at its centre, which is JNANAM eq. 59's centre of pressure for constant pressure.
// v_B is the velocity of the spacecraft relative to the (non-rotating) atmosphere.
[[nodiscard]] Eigen::Vector3d aerodynamicTorque(const BoxSurfaces& faces, double density_kg_m3, double dragCoefficient,
                                                const Eigen::Vector3d& v_B);

// JNANAM eq. 60 applied per face: tau = sum Fs/c A (1+q) cos(i) (u_s x C_ps), lit faces only, scaled by the
// visible fraction of the Sun (penumbra).
[[nodiscard]] Eigen::Vector3d solarPressureTorque(const BoxSurfaces& faces, double pressure_N_m2, double reflection,
                                                  const Eigen::Vector3d& sunDir_B, double sunFraction);

// JNANAM eq. 61-63: m = m_const + m_var with |m_var,i| < |m_const,i| / 9. m_var is a first-order
// Gauss-Markov process per axis (stationary sigma = bound / 3, clamped to the bound), exact discretisation.
class ResidualDipole {
 public:
  ResidualDipole(const DisturbanceParams& params, std::uint64_t seed);
  void advance(double dt_s);
  [[nodiscard]] Eigen::Vector3d dipole_B_Am2() const { return mConst_ + mVar_; }
  [[nodiscard]] const Eigen::Vector3d& variablePart() const { return mVar_; }
  [[nodiscard]] Eigen::Vector3d bound() const { return bound_; }

 private:
  Eigen::Vector3d mConst_;
  Eigen::Vector3d mVar_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bound_;
  double tau_s_;
  Rng rng_;
};

// Pegasus sec. 4.1 / eq. 4.9: Gaussian torque tau_eta, band-limited white noise of PSD P sampled and held
// every Ts: per-axis sigma = sqrt(P / Ts). Samples live on the fixed grid k*Ts so the sequence does not
// depend on how the caller splits time.
class TorqueNoise {
 public:
  TorqueNoise(const DisturbanceParams& params, std::uint64_t seed);
  [[nodiscard]] const Eigen::Vector3d& at(std::int64_t t_ns);
  [[nodiscard]] double sigma() const { return sigma_; }

 private:
  double sigma_;
  std::int64_t sample_ns_;
  std::int64_t index_ = -1;
  Eigen::Vector3d value_ = Eigen::Vector3d::Zero();
  Rng rng_;
};

}  // namespace adcs::plant
