// The learned gyro zero-rate-offset temperature coefficient (flight/core/gyro_thermal.hpp): bias
// samples that follow c + k (T - T0) with MEKF-like noise, over orbits whose temperature swings like the
// plant's board (303 K sunlit, 268 K eclipse, 1500 s time constant). The coefficient must come out at k,
// not before the samples span enough temperature, and clamped to the data-sheet bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adcs/flight/gyro_thermal.hpp"

using namespace adcs::flight;

namespace {
double boardTemperature(double t_s) {  // first-order response to a sunlit/eclipse square wave, 5668 s orbit
  static double T = 293.15, last = 0.0;
  if (t_s < last) { T = 293.15; last = 0.0; }
  const bool sunlit = std::fmod(t_s, 5668.0) < 3668.0;
  const double target = sunlit ? 303.15 : 268.15;
  T += (target - T) * (1.0 - std::exp(-(t_s - last) / 1500.0));
  last = t_s;
  return T;
}
}  // namespace

TEST(FlightGyroThermal, LearnsTheCoefficientOverSunlitArcs) {
  GyroThermalModel m;
  GyroThermalParameters p;
  const Vec3 c(0.02, -0.03, 0.01);
  const Vec3 k(6.0e-4, -4.0e-4, 2.5e-4);  // rad/s/K, within the BMX160's 8.7e-4
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 2e-5);  // MEKF bias noise with sun + magnetometer
  bool usedBeforeSpan = false;
  for (double t = 0.0; t < 3.0 * 5668.0; t += 1.0) {
    const double T = boardTemperature(t);
    const bool sunlit = std::fmod(t, 5668.0) < 3668.0;
    if (!sunlit) continue;  // samples only while the sun is in the filter
    const Vec3 bias = c + k * (T - 293.15) + Vec3(n(rng), n(rng), n(rng));
    m.offer(t, T, bias, p);
    if (m.span_K() < p.minSpan_K && m.coefficient(p).norm() > 0.0) usedBeforeSpan = true;
  }
  EXPECT_FALSE(usedBeforeSpan);
  EXPECT_GT(m.span_K(), 8.0);
  const Vec3 kHat = m.coefficient(p);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(kHat[i], k[i], 0.05 * std::abs(k[i])) << "axis " << i;
}

TEST(FlightGyroThermal, ClampedDisabledAndNonFinite) {
  GyroThermalModel m;
  GyroThermalParameters p;
  for (int i = 0; i < 100; ++i) {
    const double T = 280.0 + 0.2 * i;
    m.offer(10.0 * i, T, Vec3(5e-3 * (T - 280.0), 0.0, 0.0), p);  // 5e-3 rad/s/K: 6x the data sheet
  }
  EXPECT_DOUBLE_EQ(m.coefficient(p).x(), p.maxCoeff_radpsPerK);
  EXPECT_NEAR(m.coefficient(p).y(), 0.0, 1e-9);
  p.enabled = false;
  EXPECT_EQ(m.coefficient(p), Vec3::Zero());
  p.enabled = true;
  const int before = m.samples();
  EXPECT_FALSE(m.offer(2000.0, NAN, Vec3::Zero(), p));
  EXPECT_FALSE(m.offer(2001.0, 290.0, Vec3(NAN, 0, 0), p));
  EXPECT_FALSE(m.offer(995.0, 290.0, Vec3::Zero(), p));  // 5 s after the last one (period 10 s)
  EXPECT_EQ(m.samples(), before);
}
