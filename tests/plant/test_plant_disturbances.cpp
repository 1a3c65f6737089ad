// Disturbance torques against the seed equations and hand-checked values.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/plant/disturbances.hpp"
#include "adcs/plant/environment.hpp"

namespace adcs::plant {
namespace {

Geometry pegasusGeometry() {
  Geometry g;
  g.size_m = Eigen::Vector3d(0.227, 0.1, 0.1);
  g.centreOfMass_m = Eigen::Vector3d::Zero();
  g.geometricCentre_m = Eigen::Vector3d(-0.003, -0.0005, -0.0005);
  return g;
}

TEST(PlantDisturbances, BoxSurfacesOfPegasus) {
  const BoxSurfaces f = boxSurfaces(pegasusGeometry());
  EXPECT_NEAR(f[0].area_m2, 0.01, 1e-15);      // +X face 100 x 100 mm
  EXPECT_NEAR(f[2].area_m2, 0.0227, 1e-15);    // +Y face 227 x 100 mm
  EXPECT_TRUE(f[0].centreFromCom_B_m.isApprox(Eigen::Vector3d(0.1135 - 0.003, -0.0005, -0.0005)));
  EXPECT_TRUE(f[5].normal_B.isApprox(-Eigen::Vector3d::UnitZ()));
}

// JNANAM eq. 56 by hand: J = diag(1,2,3) e-3, nadir n = (1,1,0)/sqrt2 -> n x Jn = (0, 0, (2-1)e-3/2).
TEST(PlantDisturbances, GravityGradientHandValue) {
  const double mu = 6.67428e-11 * 5.972e24, r = 6871.2e3;
  const Eigen::Matrix3d j = Eigen::Vector3d(1e-3, 2e-3, 3e-3).asDiagonal();
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const Eigen::Vector3d tau = gravityGradientTorque(mu, n, r, j);
  const double w0sq = mu / (r * r * r);
  EXPECT_NEAR(tau.x(), 0.0, 1e-20);
  EXPECT_NEAR(tau.y(), 0.0, 1e-20);
  EXPECT_NEAR(tau.z(), 3.0 * w0sq * 0.5e-3, 1e-18);
  // eq. 57 with the Variables Table numbers: w_o = 1.108e-3 rad/s at 500 km.
  EXPECT_NEAR(std::sqrt(w0sq), 1.108e-3, 0.001e-3);
  // Zero along a principal axis.
  EXPECT_LT(gravityGradientTorque(mu, Eigen::Vector3d::UnitX(), r, j).norm(), 1e-25);
}

// Pegasus 2.24-2.25: flow along -x_B (flight along +x): only +X faces the flow; force -1/2 rho Cd v^2 A,
// torque = r_face x f. With the geometric-centre offset (-3, -0.5, -0.5) mm the lever arm gives y, z torques.
TEST(PlantDisturbances, AerodynamicPerFaceHandValue) {
  const BoxSurfaces f = boxSurfaces(pegasusGeometry());
  const double rho = 1.585e-12, cd = 2.0, v = 7645.3;
  const Eigen::Vector3d tau = aerodynamicTorque(f, rho, cd, Eigen::Vector3d(v, 0.0, 0.0));
  const double force = 0.5 * rho * cd * v * v * 0.01;  // on +X face, along -x
  const Eigen::Vector3d expected = f[0].centreFromCom_B_m.cross(Eigen::Vector3d(-force, 0.0, 0.0));
  EXPECT_TRUE(tau.isApprox(expected, 1e-12));
  EXPECT_NEAR(tau.y(), 0.0005 * force, 1e-22);  // (r x F)_y = r_z F_x = (-0.5 mm)(-F)
  // A body centred on its CoM has no aerodynamic torque.
  Geometry g;
  EXPECT_LT(aerodynamicTorque(boxSurfaces(g), rho, cd, Eigen::Vector3d(3000.0, -5000.0, 4000.0)).norm(), 1e-20);  // vs ~1e-8 N m per face
}

// An oblique flow hits two faces, each with its cos(theta) (max(cos, 0) of eq. 2.24).
TEST(PlantDisturbances, AerodynamicObliqueFlowSumsLitFaces) {
  Geometry g;
  g.geometricCentre_m = Eigen::Vector3d(0.06, 0.05, 0.05);  // centre 1 cm ahead of the CoM in x
  const BoxSurfaces f = boxSurfaces(g);
  const Eigen::Vector3d v_B = 7600.0 * Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const double rho = 1e-12;
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  for (int k : {0, 2}) {  // +X and +Y
    const double c = f[static_cast<std::size_t>(k)].normal_B.dot(v_B.normalized());
    expected += f[static_cast<std::size_t>(k)].centreFromCom_B_m.cross(-0.5 * rho * 2.0 * v_B.norm() * v_B * 0.01 * c);
  }
  EXPECT_TRUE(aerodynamicTorque(f, rho, 2.0, v_B).isApprox(expected, 1e-12));
}

// JNANAM eq. 60: Fs/c A (1+q) cos(i) (u_s x C_ps). Sun along +x: +X face lit at normal incidence.
TEST(PlantDisturbances, SolarPressureHandValue) {
  const BoxSurfaces f = boxSurfaces(pegasusGeometry());
  const double p = 1361.0 / 299792458.0;
  const Eigen::Vector3d tau = solarPressureTorque(f, p, 0.6, Eigen::Vector3d::UnitX(), 1.0);
  const Eigen::Vector3d expected = p * 0.01 * 1.6 * Eigen::Vector3d::UnitX().cross(f[0].centreFromCom_B_m);
  EXPECT_TRUE(tau.isApprox(expected, 1e-12));
  EXPECT_NEAR(tau.norm(), p * 0.01 * 1.6 * std::hypot(0.0005, 0.0005), 1e-20);
  // Penumbra scales it, umbra removes it.
  EXPECT_TRUE(solarPressureTorque(f, p, 0.6, Eigen::Vector3d::UnitX(), 0.25).isApprox(0.25 * expected, 1e-12));
  EXPECT_EQ(solarPressureTorque(f, p, 0.6, Eigen::Vector3d::UnitX(), 0.0).norm(), 0.0);
}

// JNANAM eq. 62-63: the variable part stays within |m_const|/9 and has the stated statistics.
TEST(PlantDisturbances, ResidualDipoleBoundsAndStatistics) {
  DisturbanceParams p;
  ResidualDipole d(p, 7);
  const Eigen::Vector3d bound = p.residualDipoleConst_B_Am2.cwiseAbs() / 9.0;
  double sumSq = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    d.advance(10.0);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(d.variablePart()[i]), bound[i] * (1.0 + 1e-15));
    sumSq += d.variablePart().x() * d.variablePart().x();
  }
  const double sigma = std::sqrt(sumSq / n);
  EXPECT_NEAR(sigma, bound.x() / 3.0, 0.05 * bound.x() / 3.0);  // clamping at 3 sigma removes ~0.3 %
  EXPECT_TRUE((d.dipole_B_Am2() - d.variablePart()).isApprox(p.residualDipoleConst_B_Am2));
}

// Pegasus sec. 4.1: PSD 1e-20 N^2 m^2/Hz sampled at 0.1 s -> sigma = sqrt(1e-19) N m, held per sample.
TEST(PlantDisturbances, TorqueNoiseSigmaAndHold) {
  DisturbanceParams p;
  TorqueNoise n(p, 3);
  EXPECT_NEAR(n.sigma(), std::sqrt(1e-19), 1e-25);
  const Eigen::Vector3d a = n.at(0);
  EXPECT_EQ(n.at(50'000'000), a);  // same 100 ms sample
  double sumSq = 0.0;
  const int samples = 100000;
  for (int k = 1; k <= samples; ++k) sumSq += n.at(static_cast<std::int64_t>(k) * 100'000'000).squaredNorm();
  EXPECT_NEAR(std::sqrt(sumSq / (3.0 * samples)), n.sigma(), 0.01 * n.sigma());
  // The grid makes the sequence independent of how time is split.
  TorqueNoise m(p, 3);
  EXPECT_EQ(m.at(5 * 100'000'000LL), [&] {
    TorqueNoise o(p, 3);
    for (int k = 0; k <= 5; ++k) (void)o.at(k * 100'000'000LL);
    return o.at(5 * 100'000'000LL);
  }());
}

// Exponential atmosphere: the table 4.3 value at 450 km, 1/e per scale height; the 500 km value of the
// same model band (Vallado table 8-4: 6.967e-13 kg/m^3).
TEST(PlantDisturbances, ExponentialAtmosphere) {
  EnvironmentConstants e;
  EXPECT_DOUBLE_EQ(atmosphereDensity(e, 450e3), 1.585e-12);
  EXPECT_NEAR(atmosphereDensity(e, 450e3 + 60.828e3), 1.585e-12 / std::exp(1.0), 1e-20);
  EXPECT_NEAR(atmosphereDensity(e, 500e3), 6.967e-13, 0.01e-13);
}

TEST(PlantDisturbances, AlbedoFraction) {
  EnvironmentConstants e;
  const Eigen::Vector3d r(6871.2e3, 0.0, 0.0);
  const double ratio = 6371.2 / 6871.2;
  EXPECT_NEAR(albedoFraction(e, r, Eigen::Vector3d::UnitX()), 0.3 * ratio * ratio, 1e-12);  // sub-solar
  EXPECT_NEAR(albedoFraction(e, r, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()), 0.3 * ratio * ratio / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(albedoFraction(e, r, -Eigen::Vector3d::UnitX()), 0.0);  // night side
}

// Pegasus eq. 2.15-2.16 and the numbers of sec. 4.1: v = 7.6453 km/s, T_O = 5605.7 s for table 4.2/4.3.
TEST(PlantDisturbances, PegasusCircularOrbit) {
  CircularOrbit o;
  const double mu = 6.67384e-11 * 5.974e24, re = 6371e3;
  EXPECT_NEAR(circularOrbitPeriod(o, mu, re), 5605.7, 0.1);
  const CircularOrbitState s0 = circularOrbitAt(o, mu, re, 0.0);
  EXPECT_NEAR(s0.r_I_m.norm(), re + 450e3, 1e-6);
  // In-plane speed (the inertial velocity also carries the node precession Omega_dot z x r of eq. 2.15b).
  const double raanDot = 2.0 * 3.141592653589793 / 31556925.261;
  const Eigen::Vector3d vPlane = s0.v_I_mps - Eigen::Vector3d(0.0, 0.0, raanDot).cross(s0.r_I_m);
  EXPECT_NEAR(vPlane.norm(), 7645.3, 0.1);
  EXPECT_NEAR((s0.v_I_mps - vPlane).norm(), raanDot * std::hypot(s0.r_I_m.x(), s0.r_I_m.y()), 1e-9);
  // Inclination: the orbit normal makes 98 deg with z.
  const Eigen::Vector3d h = s0.r_I_m.cross(vPlane).normalized();
  EXPECT_NEAR(std::acos(h.z()) * 180.0 / 3.141592653589793, 98.0, 1e-4);
  // Initial position: argument of latitude 84 deg from the node at RAAN 250 deg.
  const Eigen::Vector3d node(std::cos(250.0 * 0.017453292519943295), std::sin(250.0 * 0.017453292519943295), 0.0);
  EXPECT_NEAR(std::acos(s0.r_I_m.normalized().dot(node)) * 180.0 / 3.141592653589793, 84.0, 1e-6);
  // The velocity is the time derivative of the position.
  const double dt = 1e-3;
  const Eigen::Vector3d numeric = (circularOrbitAt(o, mu, re, dt).r_I_m - circularOrbitAt(o, mu, re, -dt).r_I_m) / (2 * dt);
  EXPECT_LT((numeric - s0.v_I_mps).norm(), 1e-4);
  // One period later the satellite is back (up to the node precession of eq. 2.15b).
  const CircularOrbitState s1 = circularOrbitAt(o, mu, re, 5605.7 + 0.0);
  EXPECT_LT((s1.r_I_m - s0.r_I_m).norm(), 2.0 * 3.141592653589793 * 5605.7 / 31556925.261 * 6821e3 + 1000.0);
}

}  // namespace
}  // namespace adcs::plant
