// The LQR's rate filter (flight/core/rate_filter.hpp) against a rigid body driven by a known,
// changing torque and measured by a noisy gyro: the filter must cut the noise by the first-order
// factor sqrt(a / (2 - a)), follow the commanded torque without the lag a plain low-pass has, and
// pass the measurement through when it is switched off or its inputs are not finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "adcs/flight/rate_filter.hpp"

using namespace adcs::flight;

namespace {
constexpr double kDt = 0.1;      // s, the 10 Hz cycle
constexpr double kSigma = 7e-4;  // rad/s per sample: the Pegasus gyro, 0.0181 deg/s/sqrt(Hz) at 10 Hz
const Vec3 kJ{2.7e-3, 8.3e-3, 8.3e-3};

// A torque that switches sign every 40 s on each axis (a slew): the rate ramps at |tau|/J.
Vec3 torque(double t) {
  const double s = std::fmod(t, 80.0) < 40.0 ? 1.0 : -1.0;
  return Vec3(2e-6, -3e-6, 4e-6) * s;
}

struct Stats {
  double rmsError{0.0};  // filtered rate minus truth, all axes
  double rmsNoise{0.0};  // measurement minus truth
};

Stats fly(double tau_s, bool feedForward, unsigned seed, int steps = 6000) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, kSigma);
  LqrRateFilter f;
  Vec3 w(1e-3, -2e-3, 5e-4);
  double e2 = 0.0, m2 = 0.0;
  int count = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const Vec3 tq = torque(t);
    w += kDt * tq.cwiseQuotient(kJ);  // the torque of the dipole commanded last cycle, over this one
    const Vec3 meas = w + Vec3(n(rng), n(rng), n(rng));
    const Vec3& est = f.update(meas, true, feedForward ? tq : Vec3::Zero(), kJ, kDt, tau_s);
    if (k > 200) {
      e2 += (est - w).squaredNorm();
      m2 += (meas - w).squaredNorm();
      ++count;
    }
  }
  return {std::sqrt(e2 / (3.0 * count)), std::sqrt(m2 / (3.0 * count))};
}
}  // namespace

TEST(FlightRateFilter, CutsTheGyroNoiseByTheFirstOrderFactorWithTheTorqueFedForward) {
  const double tau = 2.0;
  const double a = kDt / (tau + kDt);
  const double expected = kSigma * std::sqrt(a / (2.0 - a));  // 0.157 sigma
  for (unsigned seed : {1u, 2u, 3u}) {
    const Stats s = fly(tau, true, seed);
    EXPECT_NEAR(s.rmsNoise, kSigma, 0.05 * kSigma);
    EXPECT_NEAR(s.rmsError, expected, 0.1 * expected) << "seed " << seed;
  }
}

TEST(FlightRateFilter, WithoutTheFeedForwardTheSlewLagsTheFilter) {
  // The plain low-pass lags a ramp of |tau|/J by tau x |tau|/J (here up to 2 x 4.8e-4 rad/s): the
  // feed-forward is what makes a 2 s filter harmless to the LQR's own torque.
  const Stats withFf = fly(2.0, true, 7);
  const Stats withoutFf = fly(2.0, false, 7);
  EXPECT_GT(withoutFf.rmsError, 3.0 * withFf.rmsError);
}

TEST(FlightRateFilter, OffItIsTheMeasurement) {
  LqrRateFilter f;
  const Vec3 m(1e-3, 2e-3, -3e-3);
  EXPECT_EQ(f.update(m, true, Vec3(1e-6, 0, 0), kJ, kDt, 0.0), m);
  EXPECT_FALSE(f.valid());
}

TEST(FlightRateFilter, StartsOnTheFirstMeasurementAndPredictsWithoutOne) {
  LqrRateFilter f;
  const Vec3 m(1e-3, 0.0, 0.0);
  EXPECT_EQ(f.update(m, true, Vec3::Zero(), kJ, kDt, 2.0), m);
  EXPECT_TRUE(f.valid());
  // No gyro sample: the commanded torque alone moves the rate.
  const Vec3 tq(2.7e-6, 0.0, 0.0);  // 1e-3 rad/s^2 on x
  const Vec3 r = f.update(Vec3(5.0, 5.0, 5.0), false, tq, kJ, kDt, 2.0);
  EXPECT_NEAR(r.x(), 1e-3 + 1e-4, 1e-12);
  EXPECT_EQ(r.y(), 0.0);
}

TEST(FlightRateFilter, NonFiniteInputsNeverReachTheOutput) {
  LqrRateFilter f;
  const Vec3 m(1e-3, 0.0, 0.0);
  f.update(m, true, Vec3::Zero(), kJ, kDt, 2.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 r1 = f.update(m, true, Vec3(nan, 0.0, 0.0), kJ, kDt, 2.0);
  EXPECT_TRUE(r1.allFinite());
  const Vec3 r2 = f.update(Vec3(nan, 0.0, 0.0), true, Vec3::Zero(), kJ, kDt, 2.0);
  EXPECT_TRUE(r2.allFinite());
  EXPECT_FALSE(f.valid());  // restarts on the next good sample
  EXPECT_EQ(f.update(m, true, Vec3::Zero(), kJ, kDt, 2.0), m);
}
