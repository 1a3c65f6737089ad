// Pins the plant's attitude helpers against Eigen (ARCHITECTURE.md: plant and flight keep their own
// helpers; a shared sign error would cancel in the closed loop, so each side is pinned to Eigen).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "adcs/plant/attitude.hpp"
#include "adcs/plant/rigid_body.hpp"

namespace adcs::plant {
namespace {

Eigen::Quaterniond toEigen(const Quat& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

Quat randomQuat(int k) {
  const Eigen::Vector3d axis(std::sin(1.3 * k + 0.2), std::cos(0.7 * k), std::sin(2.1 * k + 1.0));
  return quatFromAxisAngle(axis, 0.37 * k - 2.0);
}

TEST(PlantConvention, ProductMatchesEigenHamilton) {
  for (int k = 0; k < 20; ++k) {
    const Quat a = randomQuat(k), b = randomQuat(k + 7);
    const Eigen::Quaterniond e = toEigen(a) * toEigen(b);
    const Quat p = quatMultiply(a, b);
    EXPECT_NEAR(p[0], e.w(), 1e-15);
    EXPECT_NEAR(p[1], e.x(), 1e-15);
    EXPECT_NEAR(p[2], e.y(), 1e-15);
    EXPECT_NEAR(p[3], e.z(), 1e-15);
  }
}

TEST(PlantConvention, RotationMatchesEigen) {
  for (int k = 0; k < 20; ++k) {
    const Quat q = randomQuat(k);
    const Eigen::Vector3d v(0.3, -1.2, 2.5);
    EXPECT_TRUE(dcmFromQuat(q).isApprox(toEigen(q).toRotationMatrix(), 1e-14));
    EXPECT_TRUE(rotate(q, v).isApprox(toEigen(q) * v, 1e-14));
    EXPECT_TRUE(rotate(quatConj(q), v).isApprox(toEigen(q).conjugate() * v, 1e-14));
  }
}

TEST(PlantConvention, AxisAngleMatchesEigen) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const Quat q = quatFromAxisAngle(axis, 0.8);
  const Eigen::Quaterniond e(Eigen::AngleAxisd(0.8, axis));
  EXPECT_NEAR(q[0], e.w(), 1e-15);
  EXPECT_NEAR(q[1], e.x(), 1e-15);
  EXPECT_NEAR(q[2], e.y(), 1e-15);
  EXPECT_NEAR(q[3], e.z(), 1e-15);
}

// q_BI with B turned +90 deg about z_I: the inertial x axis appears as -y in body components.
TEST(PlantConvention, QBIMapsInertialToBody) {
  const Quat q_BI = quatConj(quatFromAxisAngle(Eigen::Vector3d::UnitZ(), 0.5 * 3.141592653589793));
  // (q_BI is the inverse of the active rotation that carries I's axes onto B's.)
  const Eigen::Vector3d xI_B = rotate(q_BI, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(xI_B.x(), 0.0, 1e-15);
  EXPECT_NEAR(xI_B.y(), -1.0, 1e-15);
}

// Kinematics sign: spinning at +w about body z, a fixed inertial vector turns by -w t in body components.
TEST(PlantConvention, KinematicsSignAgainstEigen) {
  const double w = 0.3, t = 2.0;
  RigidBody body(Eigen::Matrix3d::Identity());
  RigidState s;
  s.omega_BI_B_radps = Eigen::Vector3d(0.0, 0.0, w);
  for (int k = 0; k < 2000; ++k) s = body.rk4Step(s, 0.0, t / 2000.0, [](double, const Quat&, const Eigen::Vector3d&) {
    return Eigen::Vector3d::Zero().eval();
  });
  const Eigen::Vector3d x_B = rotate(s.q_BI, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(x_B.x(), std::cos(w * t), 1e-12);
  EXPECT_NEAR(x_B.y(), -std::sin(w * t), 1e-12);
  // Same result from Eigen: q_BI(t) = conj(AngleAxis(w t, z)).
  const Eigen::Quaterniond e = Eigen::Quaterniond(Eigen::AngleAxisd(w * t, Eigen::Vector3d::UnitZ())).conjugate();
  EXPECT_TRUE(x_B.isApprox(e * Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(PlantConvention, DerivativeIsFirstOrderOfExactRotation) {
  const Quat q = randomQuat(3);
  const Eigen::Vector3d w(0.1, -0.2, 0.05);
  const double h = 1e-6;
  // Exact: q(t+h) = conj(exp(w h)) (x) q  for q_BI with body rate w.
  const Quat dq = quatConj(quatFromAxisAngle(w, w.norm() * h));
  const Quat numeric = (quatMultiply(dq, q) - q) / h;
  EXPECT_TRUE(numeric.isApprox(quatDerivative(q, w), 1e-5));
}

TEST(PlantConvention, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1.0, -2.0, 0.5), b(0.3, 0.7, -1.1);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b)));
}

}  // namespace
}  // namespace adcs::plant
