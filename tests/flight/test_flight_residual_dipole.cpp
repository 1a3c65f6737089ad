// The online residual-dipole estimator (flight/core/residual_dipole.hpp) against a rigid body whose
// residual dipole is known: eq. 61 torque m x B, Euler's equation, a field that turns in the body as it
// does over an orbit, BMX160-like gyro noise. The estimate must reach the true dipole; a wrong sign in
// the torque model (m x B vs B x m) or in the Jacobian would make it converge to -m or not at all.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adcs/flight/residual_dipole.hpp"

using namespace adcs::flight;

namespace {
struct Body {
  Vec3 J{2.1667e-3, 2.1667e-3, 2.1667e-3};
  Vec3 w{0.002, -0.001, 0.0015};
  Vec3 mRes{0.052, 0.047, 0.041};
  void advance(const Vec3& mCmd, const Vec3& b, double dt, int substeps = 10) {
    const double h = dt / substeps;
    for (int i = 0; i < substeps; ++i) {
      const Vec3 tq = (mCmd + mRes).cross(b) - w.cross(J.cwiseProduct(w));
      w += h * tq.cwiseQuotient(J);
    }
  }
};

// A field of 30 uT that turns about a tilted axis at twice the orbit rate (the body sees B rotate
// like that when it is nadir pointing in a polar orbit).
Vec3 field(double t) {
  const double a = 2.0 * 1.1e-3 * t;
  const Vec3 v(std::cos(a), 0.3 * std::sin(a), std::sin(a));
  return 30e-6 * v.normalized();
}
}  // namespace

TEST(FlightResidualDipole, ConvergesToTheTrueDipoleFromMHat) {
  Body body;
  ResidualDipoleEstimator est;
  ResidualDipoleParameters p;
  const Vec3 mHat(0.048, 0.051, 0.047);  // eq. 86's m_hat, off the truth by up to 6 mA m^2
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 2.7e-4);  // 0.007 deg/s/sqrt(Hz) sampled at 10 Hz
  const double dt = 0.1;
  Vec3 mCmd = Vec3::Zero();
  for (int k = 0; k < 20000; ++k) {  // 2000 s
    const double t = k * dt;
    const Vec3 b = field(t);
    const Vec3 gyro = body.w + Vec3(n(rng), n(rng), n(rng));
    ASSERT_TRUE(est.update(gyro, b, mCmd, mHat, body.J, dt, p));
    // The controller's command: cancel the current estimate plus a small PD-like dither.
    mCmd = -est.dipole_B_Am2() + 0.01 * Vec3(std::sin(0.01 * t), std::cos(0.013 * t), std::sin(0.007 * t));
    body.advance(mCmd, b, dt);
  }
  const Vec3 err = est.dipole_B_Am2() - body.mRes;
  // Without the filter (m_hat of eq. 86 alone) the error would be (mHat - mRes), 6 mA m^2 on y.
  ASSERT_GT((mHat - body.mRes).cwiseAbs().maxCoeff(), 5e-3);
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 1.0e-3) << "estimate " << est.dipole_B_Am2().transpose();
  // The reported sigma is honest: the error lies within 4 sigma on every axis.
  const Vec3 sigma = est.dipoleSigma_B_Am2();
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(err[i]), 4.0 * sigma[i] + 1e-4) << "axis " << i;
}

TEST(FlightResidualDipole, RejectsNonFiniteInputsAndKeepsItsState) {
  ResidualDipoleEstimator est;
  ResidualDipoleParameters p;
  const Vec3 J(2e-3, 2e-3, 2e-3);
  ASSERT_TRUE(est.update(Vec3::Zero(), Vec3(3e-5, 0, 0), Vec3::Zero(), Vec3(0.01, 0.02, 0.03), J, 0.1, p));
  const Vec3 before = est.dipole_B_Am2();
  EXPECT_FALSE(est.update(Vec3(NAN, 0, 0), Vec3(3e-5, 0, 0), Vec3::Zero(), Vec3::Zero(), J, 0.1, p));
  EXPECT_FALSE(est.update(Vec3::Zero(), Vec3(3e-5, 0, 0), Vec3::Zero(), Vec3::Zero(), J, 0.0, p));
  EXPECT_EQ(est.dipole_B_Am2(), before);
  EXPECT_EQ(before, Vec3(0.01, 0.02, 0.03));  // initialised from the prior
}

TEST(FlightResidualDipole, AGyroOutlierIsCountedAndDoesNotMoveTheDipole) {
  ResidualDipoleEstimator est;
  ResidualDipoleParameters p;
  const Vec3 J(2e-3, 2e-3, 2e-3);
  const Vec3 b(3e-5, 1e-5, -2e-5);
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(est.update(Vec3::Zero(), b, Vec3::Zero(), Vec3::Zero(), J, 0.1, p));
  const Vec3 before = est.dipole_B_Am2();
  ASSERT_TRUE(est.update(Vec3(0.5, 0, 0), b, Vec3::Zero(), Vec3::Zero(), J, 0.1, p));
  EXPECT_EQ(est.rejected(), 1);
  EXPECT_EQ(est.dipole_B_Am2(), before);
}
