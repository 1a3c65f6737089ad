// Sensor processing: calibration, median, sun vector (JNANAM eq. 81, Pegasus eq. 2.38), validity.
#include <gtest/gtest.h>

#include "adcs/flight/sensor_processing.hpp"

using namespace adcs::flight;

namespace {
// Photodiode currents of the seed's model (eq. 76-78): i = I_s max(0, n . s), plus albedo from nadir.
std::array<double, 6> currents(const Vec3& s_B, double Is, const Vec3& nadir_B = Vec3::Zero(), double albedo = 0.0) {
  std::array<double, 6> c{};
  const auto& n = photodiodeNormals_B();
  for (std::size_t f = 0; f < 6; ++f) c[f] = Is * (std::max(0.0, n[f].dot(s_B)) + albedo * std::max(0.0, n[f].dot(nadir_B)));
  return c;
}
}  // namespace

TEST(FlightSensors, CalibrationInvertsTheSensorModel) {
  // Sensor model eq. 71: x_S = (I + A)^-1-ish: build x_S from x_B with scale, offset, small misalignment.
  const Vec3 offset(2e-6, -1e-6, 3e-6), scale(1.02, 0.98, 1.01), mis(0.01, -0.02, 0.005);
  const Vec3 x_B(2e-5, -1e-5, 3e-5);
  // Invert calibrate(): x_B = (I + [mis x]) diag(scale) (x_S - offset)
  const Mat3 M = (Mat3::Identity() + skew(mis)) * scale.asDiagonal();
  const Vec3 x_S = M.inverse() * x_B + offset;
  EXPECT_LT((calibrate(x_S, offset, scale, mis) - x_B).norm(), 1e-18);
}

TEST(FlightSensors, MedianRejectsASpike) {
  std::array<Vec3, kMaxSamplesPerCycle> s{};
  s[0] = Vec3(1, 2, 3);
  s[1] = Vec3(1.1, 2.1, 100);
  s[2] = Vec3(0.9, 1.9, 3.1);
  const Vec3 m = medianOf(s, 3);
  EXPECT_DOUBLE_EQ(m.x(), 1.0);
  EXPECT_DOUBLE_EQ(m.y(), 2.0);
  EXPECT_DOUBLE_EQ(m.z(), 3.1);
  s[3] = Vec3(1.2, 2.2, 2.9);
  EXPECT_DOUBLE_EQ(medianOf(s, 4).x(), 1.05);
}

TEST(FlightSensors, SunVectorEq81RecoversDirection) {
  SensorParameters p;
  p.cssFullSunCurrent_A = 2e-3;
  const Vec3 s = Vec3(0.3, -0.5, 0.81).normalized();
  const SunVectorResult r = sunVectorFromCurrents(currents(s, 2e-3), p);
  ASSERT_TRUE(r.lit);
  EXPECT_LT((r.sun_B - s).norm(), 1e-12);
  EXPECT_NEAR(r.intensity, 1.0, 1e-12);
  // Eq. 81 in the seed's numbering: (i1 - i4, i6 - i5, i2 - i3) with i1=+X, i4=-X, i6=+Y, i5=-Y, i2=+Z, i3=-Z.
  const std::array<double, 6> c = {0.5, 0.1, 0.2, 0.4, 0.7, 0.0};  // +X,-X,+Y,-Y,+Z,-Z
  const Vec3 u = combineFaces(c, SunVectorMethod::OppositeFaceDifference);
  EXPECT_DOUBLE_EQ(u.x(), 0.4);
  EXPECT_DOUBLE_EQ(u.y(), -0.2);
  EXPECT_DOUBLE_EQ(u.z(), 0.7);
  // Pegasus eq. 2.38: the brighter face, signed.
  const Vec3 v = combineFaces(c, SunVectorMethod::MaxIntensity);
  EXPECT_DOUBLE_EQ(v.x(), 0.5);
  EXPECT_DOUBLE_EQ(v.y(), -0.4);
  EXPECT_DOUBLE_EQ(v.z(), 0.7);
}

TEST(FlightSensors, MaxIntensityRuleReducesAlbedoError) {
  // With albedo from nadir, eq. 2.38 keeps the sunlit face and discards the dimmer reflected one.
  SensorParameters p;
  p.cssFullSunCurrent_A = 1e-3;
  const Vec3 s = Vec3(1, 0, 0.2).normalized();
  const Vec3 nadir(-1, 0, 0);  // albedo onto the -X face, opposite to the sun
  const auto c = currents(s, 1e-3, nadir, 0.3);
  p.sunVectorMethod = SunVectorMethod::OppositeFaceDifference;
  const double errDiff = std::acos(std::clamp(sunVectorFromCurrents(c, p).sun_B.dot(s), -1.0, 1.0));
  p.sunVectorMethod = SunVectorMethod::MaxIntensity;
  const double errMax = std::acos(std::clamp(sunVectorFromCurrents(c, p).sun_B.dot(s), -1.0, 1.0));
  EXPECT_GT(errDiff, 0.05);
  EXPECT_LT(errMax, 1e-12);
}

TEST(FlightSensors, EclipseByTotalIntensity) {
  SensorParameters p;
  p.cssFullSunCurrent_A = 1e-3;
  EXPECT_FALSE(sunVectorFromCurrents(currents(Vec3(0, 1, 0), 1e-3 * 0.1), p).lit);  // 10 % light
  EXPECT_TRUE(sunVectorFromCurrents(currents(Vec3(0, 1, 0), 1e-3 * 0.5), p).lit);
  EXPECT_FALSE(sunVectorFromCurrents(std::array<double, 6>{}, p).lit);
}

TEST(FlightSensors, ValidityFromStatusRangeAndStaleness) {
  SensorParameters p;
  CycleInputs in;
  in.magnetometer.status = {true, false};
  in.magnetometer.sampleCount = 1;
  in.magnetometer.magField_S_T[0] = Vec3(2e-5, 1e-5, -3e-5);
  in.gyro.status = {true, false};
  in.gyro.sampleCount = 1;
  in.gyro.omega_S_radps[0] = Vec3(0.01, 0.02, 0.03);
  ProcessedSensors s = processSensors(in, p);
  EXPECT_TRUE(s.magUsable);
  EXPECT_TRUE(s.gyroUsable);
  in.magnetometer.status.stale = true;
  in.gyro.saturated[1] = true;
  s = processSensors(in, p);
  EXPECT_FALSE(s.magUsable);
  EXPECT_FALSE(s.gyroUsable);
  EXPECT_TRUE(s.gyroSaturated);
  in.magnetometer.status.stale = false;
  in.magnetometer.magField_S_T[0] = Vec3(2e-3, 0, 0);  // implausible 2 mT
  EXPECT_FALSE(processSensors(in, p).magUsable);
  in.magnetometer.magField_S_T[0] = Vec3(std::nan(""), 0, 0);
  EXPECT_TRUE(processSensors(in, p).nanInInputs);
  // Gyro at the selected full scale counts as saturated even without the flag.
  in.gyro.saturated[1] = false;
  in.gyro.range_radps = 125.0 * M_PI / 180.0;
  in.gyro.omega_S_radps[0] = Vec3(0.0, 125.0 * M_PI / 180.0, 0.0);
  EXPECT_TRUE(processSensors(in, p).gyroSaturated);
  // Temperature compensation of the zero-rate offset.
  in.gyro.range_radps = 34.9;
  in.gyro.omega_S_radps[0] = Vec3(0.01, 0.0, 0.0);
  p.gyroTempCoeff_radpsPerK = Vec3(0.001, 0, 0);
  in.temperature = {{true, false}, 308.15};
  EXPECT_NEAR(processSensors(in, p).omega_B_radps.x(), 0.0, 1e-12);
}
