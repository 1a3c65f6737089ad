// Sensor models: BMX160 scales and ranges, eq. 71-80, faults in the models.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "adcs/plant/sensors.hpp"

namespace adcs::plant {
namespace {
constexpr double kDeg = 0.017453292519943295;

TEST(PlantSensors, QuantiseRoundsAndSaturates) {
  bool sat = false;
  EXPECT_EQ(quantise(0.46e-6, 0.3e-6, 4333.0, sat), 2);  // 1.53 LSB -> 2
  EXPECT_FALSE(sat);
  EXPECT_EQ(quantise(-0.44e-6, 0.3e-6, 4333.0, sat), -1);
  EXPECT_EQ(quantise(2e-3, 0.3e-6, 4333.0, sat), 4333);
  EXPECT_TRUE(sat);
  EXPECT_EQ(quantise(std::nan(""), 1.0, 10.0, sat), 0);
  EXPECT_TRUE(sat);
}

TEST(PlantSensors, MagnetometerExactQuantisationRangeAndCoupling) {
  MagnetometerConfig c;
  c.mtqCoupling_T_per_Am2 = Eigen::Matrix3d::Identity() * 1e-5;
  MagnetometerModel m(c, 1, /*randomErrors=*/false);
  const Eigen::Vector3d b(20.1e-6, -35.02e-6, 1.5e-3);
  const MagnetometerReading r = m.sample(b, Eigen::Vector3d::Zero(), 298.15, FaultEffect{});
  EXPECT_EQ(r.raw[0], 67);     // 20.1 / 0.3
  EXPECT_EQ(r.raw[1], -117);   // -35.02 / 0.3 = -116.7
  EXPECT_EQ(r.raw[2], 5000);   // within the +-2500 uT z range
  EXPECT_FALSE(r.saturated[2]);
  EXPECT_NEAR(r.field_T.x(), 67 * 0.3e-6, 1e-15);
  const MagnetometerReading big = m.sample(Eigen::Vector3d(1.4e-3, 0.0, 0.0), Eigen::Vector3d::Zero(), 298.15, FaultEffect{});
  EXPECT_TRUE(big.saturated[0]);
  EXPECT_EQ(big.raw[0], 4333);  // 1300 uT / 0.3 uT
  // Energised magnetorquers add C m at the sensor: 0.3 A m^2 -> 3 uT = 10 LSB.
  const MagnetometerReading withMtq = m.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0.0, 0.0), 298.15, FaultEffect{});
  EXPECT_EQ(withMtq.raw[0], 10);
  // Fault offset in tesla.
  FaultEffect f;
  f.offset = Eigen::Vector3d(3e-6, 0.0, 0.0);
  EXPECT_EQ(m.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 298.15, f).raw[0], 10);
}

// eq. 71 white noise with the BMX160 0.6 uT; NoiseScale multiplies it.
TEST(PlantSensors, MagnetometerNoiseSigma) {
  MagnetometerConfig c;
  MagnetometerModel m(c, 11, true);
  double sumSq = 0.0, sum = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double v = m.sample(Eigen::Vector3d(30e-6, 0, 0), Eigen::Vector3d::Zero(), 298.15, FaultEffect{}).field_T.x() - 30e-6;
    sum += v;
    sumSq += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sumSq / n - mean * mean);
  // quantisation adds lsb^2/12 to the variance
  EXPECT_NEAR(sd, std::sqrt(0.6e-6 * 0.6e-6 + 0.3e-6 * 0.3e-6 / 12.0), 0.03e-6);
  EXPECT_NEAR(mean, 0.0, 0.02e-6);
  FaultEffect f;
  f.noiseScale = 3.0;
  sumSq = 0.0;
  for (int k = 0; k < n; ++k) {
    const double v = m.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 298.15, f).field_T.y();
    sumSq += v * v;
  }
  EXPECT_NEAR(std::sqrt(sumSq / n), 1.8e-6, 0.06e-6);
}

// BMX160 table: 262.4 LSB/(deg/s) at +-125 deg/s, scaled for the larger ranges; int16 saturation.
TEST(PlantSensors, GyroscopeScalesRangesSaturation) {
  GyroscopeConfig c;
  GyroscopeModel g(c, 1, false);
  const Eigen::Vector3d w(10.0 * kDeg, -1.0 * kDeg, 0.01 * kDeg);
  GyroscopeReading r = g.sample(w, 298.15, 0.1, FaultEffect{});
  EXPECT_EQ(r.raw[0], 2624);
  EXPECT_EQ(r.raw[1], -262);
  EXPECT_EQ(r.raw[2], 3);
  EXPECT_DOUBLE_EQ(r.lsbPerDps, 262.4);
  EXPECT_NEAR(r.rate_radps.x(), 2624 / 262.4 * kDeg, 1e-15);
  r = g.sample(Eigen::Vector3d(130.0 * kDeg, -200.0 * kDeg, 0.0), 298.15, 0.1, FaultEffect{});
  EXPECT_TRUE(r.saturated[0]);
  EXPECT_TRUE(r.saturated[1]);
  EXPECT_EQ(r.raw[0], 32767);
  EXPECT_EQ(r.raw[1], -32767);
  g.setRange(GyroRange::Dps2000);
  r = g.sample(Eigen::Vector3d(130.0 * kDeg, -200.0 * kDeg, 0.0), 298.15, 0.1, FaultEffect{});
  EXPECT_FALSE(r.saturated[0]);
  EXPECT_DOUBLE_EQ(r.lsbPerDps, 16.4);
  EXPECT_EQ(r.raw[0], 2132);   // 130 * 16.4
  EXPECT_EQ(r.raw[1], -3280);
  EXPECT_DOUBLE_EQ(gyroLsbPerDps(GyroRange::Dps250), 131.2);
  EXPECT_DOUBLE_EQ(gyroLsbPerDps(GyroRange::Dps500), 65.6);
  EXPECT_DOUBLE_EQ(gyroLsbPerDps(GyroRange::Dps1000), 32.8);
}

GyroscopeConfig noiseOnlyGyro(double sv, double su) {
  GyroscopeConfig c;
  c.range = GyroRange::Dps2000;  // keep quantisation small against the noise
  c.arwDensity_radpsPerRtHz = sv;
  c.biasRandomWalk_radps2PerRtHz = su;
  c.zeroRateOffsetBound_radps = 0.0;
  c.offsetTempDriftBound_radpsPerK = 0.0;
  c.crossAxisBound = 0.0;
  c.sensitivityTempDrift_per_K = 0.0;
  return c;
}

// eq. 74 with sigma_u = 0: the per-sample sigma is sigma_v / sqrt(dt).
TEST(PlantSensors, GyroscopeAngleRandomWalkSigma) {
  const double sv = 0.007 * kDeg * 10.0, dt = 0.1;
  GyroscopeModel g(noiseOnlyGyro(sv, 0.0), 5, true);
  double sumSq = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) sumSq += std::pow(g.sample(Eigen::Vector3d::Zero(), 298.15, dt, FaultEffect{}).rate_radps.x(), 2);
  const double lsb = kDeg / 16.4;
  EXPECT_NEAR(std::sqrt(sumSq / n), std::sqrt(sv * sv / dt + lsb * lsb / 12.0), 0.03 * sv / std::sqrt(dt));
}

// eq. 75: the bias is a random walk, Var(beta(t)) = sigma_u^2 t (across independent units).
TEST(PlantSensors, GyroscopeBiasRandomWalk) {
  const double su = 1e-4, dt = 0.1;
  const int units = 400, steps = 200;
  double sumSq = 0.0;
  for (int u = 0; u < units; ++u) {
    GyroscopeModel g(noiseOnlyGyro(0.0, su), static_cast<std::uint64_t>(1000 + u), true);
    for (int k = 0; k < steps; ++k) (void)g.sample(Eigen::Vector3d::Zero(), 298.15, dt, FaultEffect{});
    sumSq += g.bias().squaredNorm();
  }
  EXPECT_NEAR(sumSq / (3.0 * units), su * su * steps * dt, 0.12 * su * su * steps * dt);
}

// Cross-axis (2 %) and zero-rate offset (3 deg/s) are drawn within their bounds; offset drifts with T.
TEST(PlantSensors, GyroscopeUnitErrorsWithinDatasheetBounds) {
  GyroscopeConfig c;
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    GyroscopeModel g(c, seed, true);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(g.zeroRateOffset()[i]), 3.0 * kDeg);
      for (int j = 0; j < 3; ++j)
        if (i != j) {
          EXPECT_LE(std::abs(g.errorMatrix()(i, j)), 0.02);
        }
    }
  }
  GyroscopeConfig d = noiseOnlyGyro(0.0, 0.0);
  d.offsetTempDriftBound_radpsPerK = 0.05 * kDeg;
  GyroscopeModel g(d, 9, true);
  const double at25 = g.sample(Eigen::Vector3d::Zero(), 298.15, 0.1, FaultEffect{}).rate_radps.x();
  const double at45 = g.sample(Eigen::Vector3d::Zero(), 318.15, 0.1, FaultEffect{}).rate_radps.x();
  EXPECT_NEAR(at25, 0.0, 1e-12);
  EXPECT_LE(std::abs(at45), 20.0 * 0.05 * kDeg + kDeg / 16.4);
  EXPECT_GT(std::abs(at45), 0.0);
}

TEST(PlantSensors, TemperatureRegister) {
  TemperatureConfig c;
  TemperatureSensorModel t(c, 1, false);
  const TemperatureReading r = t.sample(296.15 + 1.0, FaultEffect{});
  EXPECT_EQ(r.raw, 500);  // 1 K / 0.002 K/LSB
  EXPECT_NEAR(r.temperature_K, 297.15, 1e-12);
  for (std::uint64_t s = 1; s < 30; ++s) EXPECT_LE(std::abs(TemperatureSensorModel(c, s, true).offset_K()), 2.0);
}

TEST(PlantSensors, ThermalProfileFollowsSunFraction) {
  TemperatureConfig c;
  ThermalModel m(c);
  m.advance(1500.0, 1.0);
  EXPECT_NEAR(m.temperature_K(), 303.15 + (293.15 - 303.15) * std::exp(-1.0), 1e-9);
  for (int k = 0; k < 100; ++k) m.advance(1000.0, 0.0);
  EXPECT_NEAR(m.temperature_K(), 268.15, 1e-6);
}

// eq. 76-79: I_s cos(theta) within the +-60 deg field of view, albedo from nadir, both diodes.
TEST(PlantSensors, SunSensorCosineFovAlbedo) {
  SunSensorConfig c;
  SunSensorModel s(c, 1361.0, 1, false);
  const double iS = 1361.0 * 0.27e-6 * 0.35;
  EXPECT_NEAR(s.fullSunCurrent_A(), iS, 1e-15);
  const std::array<FaultEffect, kSunPanels> none{};
  const Eigen::Vector3d sun = Eigen::Vector3d(std::cos(50 * kDeg), std::sin(50 * kDeg), 0.0);  // 50 deg from +X, 40 from +Y
  SunSensorReading r = s.sample(sun, 1.0, -Eigen::Vector3d::UnitZ(), 0.0, none);
  EXPECT_NEAR(r.current_A[0][0], iS * std::cos(50 * kDeg), 1e-18);
  EXPECT_NEAR(r.current_A[0][1], iS * std::cos(50 * kDeg), 1e-18);
  EXPECT_NEAR(r.current_A[2][0], iS * std::cos(40 * kDeg), 1e-18);
  EXPECT_EQ(r.current_A[1][0], 0.0);
  // 65 deg off the +X normal: outside the field of view.
  r = s.sample(Eigen::Vector3d(std::cos(65 * kDeg), 0.0, std::sin(65 * kDeg)), 1.0, -Eigen::Vector3d::UnitZ(), 0.0, none);
  EXPECT_EQ(r.current_A[0][0], 0.0);
  EXPECT_NEAR(r.current_A[4][0], iS * std::cos(25 * kDeg), 1e-18);
  // Penumbra scales the direct part; albedo arrives on the nadir-facing (-Z) panel.
  r = s.sample(Eigen::Vector3d::UnitX(), 0.5, -Eigen::Vector3d::UnitZ(), 0.2, none);
  EXPECT_NEAR(r.current_A[0][0], 0.5 * iS, 1e-18);
  EXPECT_NEAR(r.current_A[5][0], 0.2 * iS, 1e-18);
  EXPECT_TRUE(r.valid[5][1]);
}

// eq. 80: i (1 +- 0.01 w), w ~ Poisson(1): factors on the lattice 1 +- 0.01 k, mean 1, P(w = 0) = e^-1.
TEST(PlantSensors, SunSensorShotNoise) {
  SunSensorConfig c;
  SunSensorModel s(c, 1361.0, 4, true);
  const std::array<FaultEffect, kSunPanels> none{};
  int zeros = 0, total = 0;
  double sum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const SunSensorReading r = s.sample(Eigen::Vector3d::UnitX(), 1.0, -Eigen::Vector3d::UnitZ(), 0.0, none);
    for (int d = 0; d < 2; ++d) {
      const double factor = r.current_A[0][static_cast<std::size_t>(d)] / s.fullSunCurrent_A();
      const double steps = (factor - 1.0) / 0.01;
      EXPECT_NEAR(steps, std::round(steps), 1e-6);
      zeros += std::abs(std::round(steps)) < 0.5 ? 1 : 0;
      sum += factor;
      ++total;
    }
  }
  EXPECT_NEAR(static_cast<double>(zeros) / total, std::exp(-1.0), 0.01);
  EXPECT_NEAR(sum / total, 1.0, 0.0005);
}

TEST(PlantSensors, BatteryProfileInterpolates) {
  BatteryConfig b;
  b.profile = {{0.0, 0.9}, {100.0, 0.5}, {200.0, 0.1}};
  EXPECT_DOUBLE_EQ(batteryStateOfCharge(b, -5.0), 0.9);
  EXPECT_DOUBLE_EQ(batteryStateOfCharge(b, 50.0), 0.7);
  EXPECT_DOUBLE_EQ(batteryStateOfCharge(b, 150.0), 0.3);
  EXPECT_DOUBLE_EQ(batteryStateOfCharge(b, 500.0), 0.1);
}

TEST(PlantSensors, GnssNoise) {
  GnssConfig c;
  GnssModel g(c, 2, true);
  double sumSq = 0.0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) sumSq += (g.sample(Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d::Zero(), FaultEffect{}).r_E_m - Eigen::Vector3d(7e6, 0, 0)).squaredNorm();
  EXPECT_NEAR(std::sqrt(sumSq / (3.0 * n)), 1.5, 0.05);
}

}  // namespace
}  // namespace adcs::plant
