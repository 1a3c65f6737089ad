// Round-trip properties: decode(encode(x)) == x within half a wire LSB for random in-range x;
// saturation instead of wrap-around outside the range.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "adcs/protocol/codec.hpp"

namespace adcs::protocol {
namespace {

template <typename T>
T roundTrip(const T& m) {
  auto d = decode(encode(m));
  EXPECT_TRUE(d.has_value());
  if (!d || !std::holds_alternative<T>(*d)) {
    ADD_FAILURE() << "round trip changed the message type";
    return T{};
  }
  return std::get<T>(*d);
}

class ProtocolRoundTrip : public ::testing::Test {
 protected:
  std::mt19937_64 rng{20261213};
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  std::uint8_t sync() { return static_cast<std::uint8_t>(1 + rng() % kSyncCounterMax); }
  static constexpr int kN = 20'000;
};

TEST_F(ProtocolRoundTrip, Magnetometer) {
  for (int i = 0; i < kN; ++i) {
    MagnetometerSample m{{uni(-9.8e-3, 9.8e-3), uni(-65e-6, 65e-6), uni(-1e-6, 1e-6)}, {true, false, true, false}, sync()};
    const auto d = roundTrip(m);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(d.magField_S_T[k] - m.magField_S_T[k]), resolution::kMagField_T / 2 + 1e-15);
    ASSERT_EQ(d.status, m.status);
    ASSERT_EQ(d.syncCounter, m.syncCounter);
  }
}

TEST_F(ProtocolRoundTrip, GyroEveryRange) {
  for (auto r : {GyroRange::Dps125, GyroRange::Dps250, GyroRange::Dps500, GyroRange::Dps1000, GyroRange::Dps2000}) {
    const double fs = gyroFullScale_radps(r);
    const double lsb = (std::numbers::pi / 180.0) / gyroSensitivity_LsbPerDps(r);
    EXPECT_NEAR(fs / lsb, 32767.0, 1e-6);
    for (int i = 0; i < kN / 5; ++i) {
      GyroSample g{{uni(-fs, fs), uni(-fs, fs), uni(-fs, fs)}, r, {true, false, false, false}, sync()};
      const auto d = roundTrip(g);
      ASSERT_EQ(d.range, r);
      for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(d.omega_S_radps[k] - g.omega_S_radps[k]), lsb / 2 + 1e-15);
    }
  }
}

TEST_F(ProtocolRoundTrip, SunSensorSampleThroughAssembler) {
  SunSensorAssembler asm_;
  for (int i = 0; i < kN / 10; ++i) {
    SunSensorSample s;
    for (auto& c : s.current) {
      if (rng() % 7 != 0) c = uni(0.0, 511.75e-6);
    }
    s.status.valid = true;
    s.syncCounter = sync();
    std::optional<SunSensorSample> out;
    for (const auto& f : encodeSunSensor(s)) {
      auto m = decode(f);
      ASSERT_TRUE(m && std::holds_alternative<SunSensorGroup>(*m));
      out = asm_.add(std::get<SunSensorGroup>(*m));
    }
    ASSERT_TRUE(out.has_value());
    ASSERT_EQ(out->syncCounter, s.syncCounter);
    for (std::size_t k = 0; k < s.current.size(); ++k) {
      ASSERT_EQ(out->current[k].has_value(), s.current[k].has_value());
      if (s.current[k]) {
        ASSERT_LE(std::fabs(*out->current[k] - *s.current[k]), resolution::kPhotodiode_A / 2 + 1e-15);
      }
    }
  }
}

TEST_F(ProtocolRoundTrip, SunAssemblerRestartsOnNewCycle) {
  SunSensorAssembler a;
  SunSensorSample s;
  s.syncCounter = 4;
  const auto g = splitSunSensor(s);
  EXPECT_FALSE(a.add(g[0]));
  EXPECT_FALSE(a.add(g[1]));
  auto late = g[2];
  late.syncCounter = 5;  // group 2 of the next cycle: the incomplete set of cycle 4 is dropped
  EXPECT_FALSE(a.add(late));
  EXPECT_FALSE(a.add(g[0]));  // counter 4 again restarts
}

TEST_F(ProtocolRoundTrip, GnssFix) {
  GnssFixAssembler a;
  for (int i = 0; i < kN / 10; ++i) {
    GnssFix fix{{uni(-8e6, 8e6), uni(-8e6, 8e6), uni(-8e6, 8e6)},
                {uni(-8000, 8000), uni(-8000, 8000), uni(-8000, 8000)}, true, static_cast<std::uint8_t>(i & 0x0F)};
    std::optional<GnssFix> out;
    for (const auto& f : encodeGnssFix(fix)) {
      auto m = decode(f);
      ASSERT_TRUE(m && std::holds_alternative<GnssAxisState>(*m));
      out = a.add(std::get<GnssAxisState>(*m));
    }
    ASSERT_TRUE(out.has_value());
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_LE(std::fabs(out->r_E_m[k] - fix.r_E_m[k]), resolution::kGnssPosition_m / 2 + 1e-9);
      ASSERT_LE(std::fabs(out->v_E_mps[k] - fix.v_E_mps[k]), resolution::kGnssVelocity_mps / 2 + 1e-12);
    }
  }
}

TEST_F(ProtocolRoundTrip, AdcsTelemetryAndQuaternionResolution) {
  double worstAngle_rad = 0.0;
  for (int i = 0; i < kN; ++i) {
    std::array<double, 4> q{uni(-1, 1), uni(-1, 1), uni(-1, 1), uni(-1, 1)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (auto& c : q) c /= n;
    const auto d = roundTrip(AdcsAttitudeEstimate{q});
    double dot = 0.0;
    double nd = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      ASSERT_LE(std::fabs(d.q_BI[k] - q[k]), resolution::kQuaternion / 2 + 1e-15);
      dot += d.q_BI[k] * q[k];
      nd += d.q_BI[k] * d.q_BI[k];
    }
    // Rotation angle between the sent and the received (renormalised) attitude.
    const double c = std::min(1.0, std::fabs(dot) / std::sqrt(nd));
    worstAngle_rad = std::max(worstAngle_rad, 2.0 * std::acos(c));
  }
  // docs/icd.md: quantisation error of q_BI is below 0.01 deg (worst case 2*sqrt(4)*(0.5/32767) rad).
  EXPECT_LT(worstAngle_rad * 180.0 / std::numbers::pi, 0.01);

  for (int i = 0; i < kN; ++i) {
    AdcsRateEstimate r{{uni(-3.2, 3.2), uni(-0.1, 0.1), uni(-1e-3, 1e-3)}, static_cast<AdcsMode>(rng() % 4),
                       (rng() & 1) != 0, (rng() & 2) != 0, (rng() & 4) != 0, sync()};
    const auto d = roundTrip(r);
    ASSERT_EQ(d.mode, r.mode);
    ASSERT_EQ(d.eclipse, r.eclipse);
    ASSERT_EQ(d.estimateValid, r.estimateValid);
    ASSERT_EQ(d.controlActive, r.controlActive);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(d.omega_BI_B_radps[k] - r.omega_BI_B_radps[k]), resolution::kRate_radps / 2 + 1e-15);
    AdcsGyroBias b{{uni(-0.065, 0.065), uni(-0.01, 0.01), 0.0}, {true, false, true, false, true, false}, sync()};
    const auto db = roundTrip(b);
    ASSERT_EQ(db.sensorValidity, b.sensorValidity);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(db.gyroBias_B_radps[k] - b.gyroBias_B_radps[k]), resolution::kGyroBias_radps / 2 + 1e-15);
    AdcsAttitudeError e{{uni(-3.14, 3.14), uni(-0.01, 0.01), 0.0}, true, false, sync()};
    const auto de = roundTrip(e);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(de.attitudeError_B_rad[k] - e.attitudeError_B_rad[k]), resolution::kAttitudeError_rad / 2 + 1e-15);
  }
}

TEST_F(ProtocolRoundTrip, AdcsResidualDipoleWithinHalfAnLsb) {
  for (int i = 0; i < kN; ++i) {
    const AdcsResidualDipole r{{uni(-0.5, 0.5), uni(-0.5, 0.5), uni(-1e-3, 1e-3)}, (rng() & 1) != 0, (rng() & 2) != 0,
                               uni(0.0, kResidualDipoleSigmaMax_Am2), sync()};
    const auto d = roundTrip(r);
    ASSERT_EQ(d.estimationEnabled, r.estimationEnabled);
    ASSERT_EQ(d.estimateActive, r.estimateActive);
    ASSERT_EQ(d.syncCounter, r.syncCounter);
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_LE(std::fabs(d.dipole_B_Am2[k] - r.dipole_B_Am2[k]), resolution::kResidualDipole_Am2 / 2 + 1e-15);
    }
    ASSERT_LE(std::fabs(d.sigma_Am2 - r.sigma_Am2), resolution::kResidualDipoleSigma_Am2 / 2 + 1e-15);
  }
  // The ICD's requirement: 1e-4 A m^2 resolved (5 LSB) and +-0.5 A m^2 (the default residualMaxDipole) covered.
  EXPECT_LE(resolution::kResidualDipole_Am2, 1e-4 / 5 + 1e-18);
  EXPECT_GE(32767 * resolution::kResidualDipole_Am2, 0.5);
}

TEST_F(ProtocolRoundTrip, AdcsResidualDipoleSaturatesAndNanIsClear) {
  const double inf = std::numeric_limits<double>::infinity();
  // Beyond the range: the largest code, never -32768 (reserved); sigma above 0.0063 -> the top code.
  const auto big = roundTrip(AdcsResidualDipole{{1.0, -1.0, inf}, true, true, 0.02, 1});
  EXPECT_NEAR(big.dipole_B_Am2[0], 32767 * 2e-5, 1e-12);
  EXPECT_NEAR(big.dipole_B_Am2[1], -32767 * 2e-5, 1e-12);
  EXPECT_NEAR(big.dipole_B_Am2[2], 32767 * 2e-5, 1e-12);
  EXPECT_NEAR(big.sigma_Am2, kResidualDipoleSigmaMax_Am2, 1e-12);
  // At the range ends exactly.
  const auto ends = roundTrip(AdcsResidualDipole{{0.65534, -0.65534, 0.0}, true, true, 0.0063, 1});
  EXPECT_NEAR(ends.dipole_B_Am2[0], 0.65534, 1e-12);
  EXPECT_NEAR(ends.dipole_B_Am2[1], -0.65534, 1e-12);
  EXPECT_NEAR(ends.sigma_Am2, 0.0063, 1e-12);
  // NaN dipole: 0 (the flags say whether to use it); NaN sigma: the top code, never "converged" (0).
  const auto nan = roundTrip(AdcsResidualDipole{{std::nan(""), 0.01, 0.0}, true, false, std::nan(""), 1});
  EXPECT_EQ(nan.dipole_B_Am2[0], 0.0);
  EXPECT_NEAR(nan.dipole_B_Am2[1], 0.01, 1e-12);
  EXPECT_NEAR(nan.sigma_Am2, kResidualDipoleSigmaMax_Am2, 1e-12);
  EXPECT_FALSE(nan.estimateActive);
  EXPECT_EQ(roundTrip(AdcsResidualDipole{{}, false, false, -1.0, 1}).sigma_Am2, 0.0);  // negative: clamps to 0
  EXPECT_EQ(roundTrip(AdcsResidualDipole{{}, false, false, 0.0, 0}).syncCounter, 1);   // counter clamped into 1..240
}

TEST_F(ProtocolRoundTrip, MtqBatteryTemperature) {
  for (int i = 0; i < kN; ++i) {
    MtqCommand c{{uni(-1, 1), uni(-1, 1), uni(-1, 1)}, {(rng() & 1) != 0, (rng() & 2) != 0, (rng() & 4) != 0}, sync()};
    const auto d = roundTrip(c);
    ASSERT_EQ(d.enabled, c.enabled);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(d.duty[k] - c.duty[k]), resolution::kDuty / 2 + 1e-15);
    MtqStatus s{{uni(-0.6, 0.6), uni(-0.4, 0.4), 0.0}, {true, false, true, false}, sync()};
    const auto ds = roundTrip(s);
    ASSERT_EQ(ds.faults, s.faults);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_LE(std::fabs(ds.coilCurrent_A[k] - s.coilCurrent_A[k]), resolution::kCoilCurrent_A / 2 + 1e-15);
    BatteryState b{uni(0, 65), uni(-32, 32), uni(0, 1), uni(200, 380), {true, true, false}, sync()};
    const auto db = roundTrip(b);
    ASSERT_LE(std::fabs(db.voltage_V - b.voltage_V), resolution::kBatteryVoltage_V / 2 + 1e-12);
    ASSERT_LE(std::fabs(db.current_A - b.current_A), resolution::kBatteryCurrent_A / 2 + 1e-12);
    ASSERT_LE(std::fabs(db.stateOfCharge - b.stateOfCharge), resolution::kStateOfCharge / 2 + 1e-12);
    ASSERT_LE(std::fabs(db.temperature_K - b.temperature_K), 0.5 + 1e-9);
    ImuTemperature t{uni(233.15, 358.15), {true, false, false, false}, sync()};  // -40..85 degC (JNANAM)
    ASSERT_LE(std::fabs(roundTrip(t).temperature_K - t.temperature_K), resolution::kImuTemperature_K / 2 + 1e-9);
  }
}

TEST_F(ProtocolRoundTrip, OutOfRangeSaturatesNeverWrapsNorHitsReserved) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto m = roundTrip(MagnetometerSample{{1.0, -1.0, inf}, {}, 1});
  EXPECT_NEAR(m.magField_S_T[0], 32767 * 0.3e-6, 1e-12);
  EXPECT_NEAR(m.magField_S_T[1], -32767 * 0.3e-6, 1e-12);
  EXPECT_NEAR(m.magField_S_T[2], 32767 * 0.3e-6, 1e-12);
  const auto nanMag = roundTrip(MagnetometerSample{{std::nan(""), 0.0, 0.0}, {}, 1});
  EXPECT_EQ(nanMag.magField_S_T[0], 0.0);
  EXPECT_EQ(roundTrip(MtqCommand{{2.0, -2.0, 0.0}, {}, 1}).duty[0], 1.0);
  EXPECT_EQ(roundTrip(MtqCommand{{2.0, -2.0, 0.0}, {}, 1}).duty[1], -1.0);
  EXPECT_EQ(roundTrip(BatteryState{-1.0, 0, 2.0, 0.0, {}, 1}).stateOfCharge, 1.0);
  EXPECT_EQ(roundTrip(Sync{0}).counter, 1);
  EXPECT_EQ(roundTrip(Sync{250}).counter, 240);
  const auto sun = roundTrip(SunSensorGroup{1, {-1.0, 1.0, std::nullopt, 0.0}, {}, 1});
  EXPECT_EQ(*sun.current[0], 0.0);
  EXPECT_NEAR(*sun.current[1], 4094 * 0.125e-6, 1e-15);  // saturates below the 0xFFF "unavailable" code
}

}  // namespace
}  // namespace adcs::protocol
