// Rigid-body dynamics (Pegasus eq. 2.6, 2.13b, 2.14): conservation, the symmetric top, RK4 order.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/plant/rigid_body.hpp"

namespace adcs::plant {
namespace {

const auto kNoTorque = [](double, const Quat&, const Eigen::Vector3d&) { return Eigen::Vector3d::Zero().eval(); };

// Pegasus table 4.1 / eq. 4.1: the full tensor with products of inertia.
Eigen::Matrix3d pegasusInertia() {
  Eigen::Matrix3d j;
  j << 2.70e-3, -2.43e-6, -2.43e-6, -2.43e-6, 8.30e-3, -40.55e-6, -2.43e-6, -40.55e-6, 8.30e-3;
  return j;
}

TEST(PlantDynamics, EulerEquationMatchesHandComputation) {
  // omega x J omega with J = diag(1,2,3), omega = (1,1,1): J w = (1,2,3), w x Jw = (1*3-1*2, 1*1-1*3, 1*2-1*1)
  RigidBody body(Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal());
  const Eigen::Vector3d wd = body.omegaDot(Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_NEAR(wd.x(), (0.5 - 1.0) / 1.0, 1e-15);
  EXPECT_NEAR(wd.y(), (0.0 - (-2.0)) / 2.0, 1e-15);
  EXPECT_NEAR(wd.z(), (0.0 - 1.0) / 3.0, 1e-15);
}

// Torque-free tumbling of the full Pegasus tensor over 1e5 RK4 steps of 10 ms (1000 s): kinetic energy,
// |H| and the inertial H vector are conserved, the quaternion stays unit.
TEST(PlantDynamics, TorqueFreeConservation100kSteps) {
  RigidBody body(pegasusInertia());
  RigidState s;
  s.q_BI = quatNormalized(Quat(0.9, 0.1, -0.3, 0.2));
  s.omega_BI_B_radps = Eigen::Vector3d(0.0873, -0.0873, 0.0873);  // the JNANAM detumbling case pi/6 per axis / 6
  const double e0 = body.kineticEnergy(s.omega_BI_B_radps);
  const Eigen::Vector3d h0 = body.angularMomentum_I_Nms(s);
  double maxNormErr = 0.0;
  for (int k = 0; k < 100000; ++k) {
    s = body.rk4Step(s, 0.01 * k, 0.01, kNoTorque);
    maxNormErr = std::max(maxNormErr, std::abs(s.q_BI.norm() - 1.0));
  }
  EXPECT_NEAR(body.kineticEnergy(s.omega_BI_B_radps) / e0, 1.0, 1e-9);
  EXPECT_NEAR(body.angularMomentum_I_Nms(s).norm() / h0.norm(), 1.0, 1e-9);
  EXPECT_LT((body.angularMomentum_I_Nms(s) - h0).norm() / h0.norm(), 1e-8);
  EXPECT_LT(maxNormErr, 1e-14);
}

// Axisymmetric body J = diag(I, I, I3), omega_z constant: the transverse rate rotates at
// lambda = (I3 - I)/I * omega_z (omega_x = w0 cos(lambda t), omega_y = w0 sin(lambda t)).
TEST(PlantDynamics, SymmetricTopAnalytic) {
  const double iT = 2.0e-3, i3 = 3.5e-3, wz = 0.5, w0 = 0.1;
  RigidBody body(Eigen::Vector3d(iT, iT, i3).asDiagonal());
  RigidState s;
  s.omega_BI_B_radps = Eigen::Vector3d(w0, 0.0, wz);
  const double lambda = (i3 - iT) / iT * wz;
  const double dt = 0.01;
  for (int k = 1; k <= 20000; ++k) {
    s = body.rk4Step(s, 0.0, dt, kNoTorque);
    if (k % 5000 == 0) {
      const double t = dt * k;
      // omega_dot_x = -(I3 - I)/I wz wy, omega_dot_y = +(I3 - I)/I wz wx -> rotation at +lambda.
      EXPECT_NEAR(s.omega_BI_B_radps.x(), w0 * std::cos(lambda * t), 1e-10) << "t=" << t;
      EXPECT_NEAR(s.omega_BI_B_radps.y(), w0 * std::sin(lambda * t), 1e-10) << "t=" << t;
      EXPECT_NEAR(s.omega_BI_B_radps.z(), wz, 1e-14);
    }
  }
  // H_I stays fixed and the body z axis cones about it at the constant nutation angle.
  const Eigen::Vector3d h_I = body.angularMomentum_I_Nms(s);
  const Eigen::Vector3d z_I = dcmFromQuat(s.q_BI).transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(h_I.normalized().dot(z_I)), std::atan2(iT * w0, i3 * wz), 1e-9);
}

// Constant torque about a principal axis from rest: omega = tau/J t, angle = tau/(2J) t^2.
TEST(PlantDynamics, ConstantTorqueAboutPrincipalAxis) {
  RigidBody body(Eigen::Vector3d(1e-3, 2e-3, 3e-3).asDiagonal());
  RigidState s;
  const double tau = 1e-6;
  const auto torque = [&](double, const Quat&, const Eigen::Vector3d&) { return Eigen::Vector3d(0.0, 0.0, tau); };
  for (int k = 0; k < 1000; ++k) s = body.rk4Step(s, 0.01 * k, 0.01, torque);
  const double t = 10.0;
  EXPECT_NEAR(s.omega_BI_B_radps.z(), tau / 3e-3 * t, 1e-12);
  const double angle = tau / (2.0 * 3e-3) * t * t;
  // q_BI = conj(rotation by angle about z)
  EXPECT_NEAR(s.q_BI[0], std::cos(0.5 * angle), 1e-12);
  EXPECT_NEAR(s.q_BI[3], -std::sin(0.5 * angle), 1e-12);
}

// The global error of RK4 falls as dt^4: errors at dt and dt/2 against a dt/64 reference.
TEST(PlantDynamics, ConvergenceOrderIsFour) {
  RigidBody body(pegasusInertia());
  RigidState s0;
  s0.q_BI = quatNormalized(Quat(0.5, 0.5, -0.5, 0.5));
  s0.omega_BI_B_radps = Eigen::Vector3d(0.8, 0.5, -0.6);
  const double tEnd = 20.0;
  const auto run = [&](int n) {
    RigidState s = s0;
    for (int k = 0; k < n; ++k) s = body.rk4Step(s, 0.0, tEnd / n, kNoTorque);
    return s;
  };
  const RigidState ref = run(64 * 400);
  const auto err = [&](const RigidState& s) {
    return (s.omega_BI_B_radps - ref.omega_BI_B_radps).norm() + (s.q_BI - ref.q_BI).norm();
  };
  const double e1 = err(run(400)), e2 = err(run(800)), e3 = err(run(1600));
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  EXPECT_NEAR(p1, 4.0, 0.3) << e1 << " " << e2;
  EXPECT_NEAR(p2, 4.0, 0.3) << e2 << " " << e3;
}

}  // namespace
}  // namespace adcs::plant
