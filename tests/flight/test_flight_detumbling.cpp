// B-dot (JNANAM eq. 1-3, 31-32) and the Pegasus gyro law (eq. 3.4-3.6).
#include <random>

#include <gtest/gtest.h>

#include "adcs/flight/allocation.hpp"
#include "adcs/flight/detumbling.hpp"

using namespace adcs::flight;

TEST(FlightDetumbling, Eq3RecoversTheRateNormalToB) {
  // In the body frame of a body spinning at omega, a fixed inertial field gives bdot = b x omega
  // (eq. 1 up to the seed's sign typesetting); eq. 3 must return omega minus its component along b.
  const Vec3 b(2e-5, -1e-5, 3e-5), w(0.1, -0.2, 0.05);
  const Vec3 bdot = b.cross(w);
  const Vec3 est = rateFromBdot(b, bdot);
  const Vec3 wPerp = w - b * b.dot(w) / b.squaredNorm();
  EXPECT_LT((est - wPerp).norm(), 1e-15);
}

TEST(FlightDetumbling, Eq32FiniteDifferenceAndFilter) {
  BdotEstimator e;
  EXPECT_FALSE(e.update(Vec3(1e-5, 0, 0), 0.1, 0.0, 0.0));
  EXPECT_TRUE(e.update(Vec3(1.1e-5, 0, 0), 0.1, 0.0, 0.0));
  EXPECT_NEAR(e.bdotRaw_B_Tps().x(), 1e-5, 1e-18);  // (b2 - b1) / 0.1
  EXPECT_NEAR(e.bdot_B_Tps().x(), 1e-5, 1e-18);
  // A gap > 1 s restarts the difference.
  EXPECT_FALSE(e.update(Vec3(5e-5, 0, 0), 3.0, 0.0, 0.0));
  // First-order filter: a step in bdot reaches 1 - exp(-1) after one time constant.
  BdotEstimator f;
  f.update(Vec3::Zero(), 0.1, 1.0, 1.0);
  f.update(Vec3::Zero(), 0.1, 1.0, 1.0);
  Vec3 b = Vec3::Zero();
  for (int k = 0; k < 10; ++k) {
    b.x() += 1e-7;  // bdot = 1e-6 T/s
    f.update(b, 0.1, 1.0, 1.0);
  }
  EXPECT_NEAR(f.bdot_B_Tps().x() / 1e-6, 1.0 - std::exp(-1.0), 0.03);
}

TEST(FlightDetumbling, BdotDipoleIsDissipative) {
  // Power of the magnetic torque m x b on omega: (m x b) . w = m . (b x w) = m . bdot = -K |bdot|^2 <= 0,
  // and after Algorithm 6 each axis keeps the sign of -bdot, so it stays <= 0.
  std::mt19937 g(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 lim(0.3, 0.3, 0.33);
  for (int i = 0; i < 500; ++i) {
    const Vec3 b = 3e-5 * Vec3(n(g), n(g), n(g)), w = 0.5 * Vec3(n(g), n(g), n(g));
    const Vec3 bdot = b.cross(w);
    Vec3 m = bdotDipole(bdot, 1e9);
    clipPerAxis(m, lim);
    EXPECT_LE(m.cross(b).dot(w), 1e-18);
    EXPECT_LE(m.cwiseAbs().maxCoeff(), 0.33);
  }
}

TEST(FlightDetumbling, GyroLawTorqueNormalToBAndTimeOptimalGain) {
  std::mt19937 g(4);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 lim(0.3, 0.3, 0.33);
  for (int i = 0; i < 200; ++i) {
    const Vec3 b = 3e-5 * Vec3(n(g), n(g), n(g)), w = Vec3(n(g), n(g), n(g));
    const Vec3 m = gyroDetumbleDipole(w, b, lim, 0.0);
    const Vec3 tau = m.cross(b);
    // Eq. 3.4: tau = -k (I - e e^T) w, parallel to the projected rate and opposed to it.
    const Vec3 e = b.normalized();
    const Vec3 wPerp = w - e * e.dot(w);
    EXPECT_NEAR(tau.normalized().dot(-wPerp.normalized()), 1.0, 1e-9);
    // Eq. 3.6: the worst axis sits exactly at its limit, none above.
    double worst = 0.0;
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(std::abs(m[a]), lim[a] * (1 + 1e-12));
      worst = std::max(worst, std::abs(m[a]) / lim[a]);
    }
    EXPECT_NEAR(worst, 1.0, 1e-12);
    // A fixed gain gives the linear law.
    const Vec3 m2 = gyroDetumbleDipole(w, b, lim, 1e-4);
    EXPECT_LT((m2.cross(b) - (-1e-4 * wPerp)).norm(), 1e-14);
  }
}
