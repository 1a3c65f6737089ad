// Convention test (ARCHITECTURE.md "Shared code"): the flight attitude helpers against Eigen.
// Hamilton product, scalar first, x_B = q_BI * x_I.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "adcs/flight/attitude.hpp"

using namespace adcs::flight;

namespace {
Eigen::Quaterniond toEigen(const Quat& q) { return {q.w, q.x, q.y, q.z}; }
Quat randomQuat(std::mt19937& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  return normalized(Quat{n(g), n(g), n(g), n(g)});
}
}  // namespace

TEST(FlightAttitude, ProductMatchesEigenHamilton) {
  std::mt19937 g(1);
  for (int i = 0; i < 100; ++i) {
    const Quat a = randomQuat(g), b = randomQuat(g);
    const Quat c = multiply(a, b);
    const Eigen::Quaterniond e = toEigen(a) * toEigen(b);
    EXPECT_NEAR(c.w, e.w(), 1e-14);
    EXPECT_NEAR(c.x, e.x(), 1e-14);
    EXPECT_NEAR(c.y, e.y(), 1e-14);
    EXPECT_NEAR(c.z, e.z(), 1e-14);
  }
}

TEST(FlightAttitude, DcmAndRotateMatchEigen) {
  std::mt19937 g(2);
  for (int i = 0; i < 100; ++i) {
    const Quat q = randomQuat(g);
    const Vec3 v(0.3, -1.2, 2.0);
    EXPECT_LT((toDcm(q) - toEigen(q).toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((rotate(q, v) - toEigen(q) * v).norm(), 1e-13);
    // dcm(a (x) b) = dcm(a) dcm(b)
    const Quat b = randomQuat(g);
    EXPECT_LT((toDcm(multiply(q, b)) - toDcm(q) * toDcm(b)).norm(), 1e-13);
    // fromDcm inverts toDcm (up to sign)
    const Quat back = fromDcm(toDcm(q));
    EXPECT_LT((toDcm(back) - toDcm(q)).norm(), 1e-12);
  }
}

TEST(FlightAttitude, ConcreteFrameChange) {
  // Body rotated +90 deg about Z relative to I: the inertial X axis is seen along body -Y.
  const Quat q_IB = fromRotationVector(Vec3(0, 0, M_PI / 2));  // active rotation taking I axes to B axes
  const Quat q_BI = conjugate(q_IB);
  const Vec3 x_B = rotate(q_BI, Vec3(1, 0, 0));
  EXPECT_NEAR(x_B.x(), 0.0, 1e-15);
  EXPECT_NEAR(x_B.y(), -1.0, 1e-15);
  EXPECT_NEAR(x_B.z(), 0.0, 1e-15);
  // Eigen's AngleAxis agrees on the rotation quaternion.
  const Eigen::Quaterniond e(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(q_IB.w, e.w(), 1e-15);
  EXPECT_NEAR(q_IB.z, e.z(), 1e-15);
}

TEST(FlightAttitude, KinematicsSign) {
  // A body spinning at +w about its Z axis sees a fixed inertial vector turn at -w about Z.
  Quat q_BI = Quat::identity();
  const Vec3 w(0, 0, 0.1);
  for (int i = 0; i < 100; ++i) q_BI = propagate(q_BI, w, 0.01);  // 1 s -> 0.1 rad
  const Vec3 x_B = rotate(q_BI, Vec3(1, 0, 0));
  EXPECT_NEAR(x_B.x(), std::cos(0.1), 1e-12);
  EXPECT_NEAR(x_B.y(), -std::sin(0.1), 1e-12);
  // Against the derivative: dq/dt = -1/2 [0, w] (x) q (finite difference).
  const Quat q0 = fromRotationVector(Vec3(0.2, -0.4, 0.7));
  const Vec3 w2(0.01, -0.03, 0.02);
  const double h = 1e-6;
  const Quat q1 = propagate(q0, w2, h);
  const Quat rhs = multiply(Quat{0.0, w2.x(), w2.y(), w2.z()}, q0);
  EXPECT_NEAR((q1.w - q0.w) / h, -0.5 * rhs.w, 1e-8);
  EXPECT_NEAR((q1.x - q0.x) / h, -0.5 * rhs.x, 1e-8);
  EXPECT_NEAR((q1.y - q0.y) / h, -0.5 * rhs.y, 1e-8);
  EXPECT_NEAR((q1.z - q0.z) / h, -0.5 * rhs.z, 1e-8);
}

TEST(FlightAttitude, RotationVectorRoundTrip) {
  const Vec3 phi(0.3, -2.0, 1.1);
  EXPECT_LT((toRotationVector(fromRotationVector(phi)) - phi).norm(), 1e-12);
  EXPECT_NEAR(rotationAngle(fromRotationVector(phi)), phi.norm(), 1e-12);
  const Eigen::AngleAxisd aa(phi.norm(), phi.normalized());
  const Quat q = fromRotationVector(phi);
  EXPECT_LT((toDcm(q) - aa.toRotationMatrix()).norm(), 1e-13);
  // Tiny angles stay unit-norm and finite.
  EXPECT_NEAR(norm(fromRotationVector(Vec3(1e-12, 0, 0))), 1.0, 1e-15);
  EXPECT_TRUE(isFinite(normalized(Quat{0, 0, 0, 0})));
}
