// Golden frames: literal byte strings computed by hand from the layouts in docs/icd.md (the DBC test
// cross-checks the same layouts independently with canmatrix).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "adcs/protocol/codec.hpp"
#include "test_helpers.hpp"

namespace adcs::protocol {
namespace {

using test::frameOf;
constexpr double kDeg = std::numbers::pi / 180.0;

template <typename T>
T decodeAs(const std::string& text) {
  auto m = decode(frameOf(text));
  EXPECT_TRUE(m.has_value()) << text << ": " << (m ? "" : toString(m.error().code));
  if (!m) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(*m)) << text;
  return std::holds_alternative<T>(*m) ? std::get<T>(*m) : T{};
}

TEST(ProtocolGolden, Sync) {
  EXPECT_EQ(formatFrameText(encode(Sync{5})), "080#05");
  EXPECT_EQ(decodeAs<Sync>("080#F0").counter, 240);
}

TEST(ProtocolGolden, NmtStartAll) {
  EXPECT_EQ(formatFrameText(encode(NmtCommand{NmtCommandSpecifier::Start, 0})), "000#0100");
  const auto m = decodeAs<NmtCommand>("000#8110");
  EXPECT_EQ(m.command, NmtCommandSpecifier::ResetNode);
  EXPECT_EQ(m.targetNode, 0x10);
}

TEST(ProtocolGolden, HeartbeatStates) {
  EXPECT_EQ(formatFrameText(encode(Heartbeat{NodeId::Adcs, NmtState::Operational})), "710#05");
  EXPECT_EQ(formatFrameText(encode(Heartbeat{NodeId::Bmx160, NmtState::BootUp})), "711#00");
  EXPECT_EQ(decodeAs<Heartbeat>("714#7F").state, NmtState::PreOperational);
  EXPECT_EQ(decodeAs<Heartbeat>("714#7F").node, NodeId::Gnss);
}

TEST(ProtocolGolden, TimeOfDay) {
  // 2026-12-13T12:00:00.250Z: 15687 days after 1984-01-01, 43'200'250 ms after midnight.
  const std::int64_t unix_ns = 1'797'163'200'250'000'000;
  const TimeOfDay t = timeOfDayFromUnix_ns(unix_ns);
  EXPECT_EQ(t.daysSince1984, 15687);
  EXPECT_EQ(t.msAfterMidnight, 43'200'250u);
  EXPECT_EQ(formatFrameText(encode(t)), "100#FA2E9302473D");
  EXPECT_EQ(unixNsFromTimeOfDay(decodeAs<TimeOfDay>("100#FA2E9302473D")), unix_ns);
}

TEST(ProtocolGolden, Emergency) {
  Emergency e{NodeId::Adcs, emcy::kDeviceSoftware, emcy::kRegGeneric | emcy::kRegManufacturer, {0x03, 0, 0, 0, 0}};
  EXPECT_EQ(formatFrameText(encode(e)), "090#0060810300000000");
  EXPECT_EQ(decodeAs<Emergency>("090#0060810300000000"), e);
}

TEST(ProtocolGolden, Magnetometer) {
  // 30 uT, -15 uT, 45.3 uT at 0.3 uT/LSB = 100, -50, 151 counts.
  MagnetometerSample m{{30e-6, -15e-6, 45.3e-6}, {true, false, false, false}, 7};
  EXPECT_EQ(formatFrameText(encode(m)), "191#6400CEFF97000107");
  const auto d = decodeAs<MagnetometerSample>("191#6400CEFF97000107");
  EXPECT_NEAR(d.magField_S_T[0], 30e-6, 1e-12);
  EXPECT_NEAR(d.magField_S_T[1], -15e-6, 1e-12);
  EXPECT_NEAR(d.magField_S_T[2], 45.3e-6, 1e-12);
  EXPECT_TRUE(d.status.valid);
  EXPECT_EQ(d.syncCounter, 7);
}

TEST(ProtocolGolden, GyroAt250dps) {
  // +-250 deg/s: 131.2 LSB/(deg/s); 1 deg/s -> 131 (0x0083), -2 deg/s -> -262 (0xFEFA); range code 3 in
  // bits 4..6 of byte 6.
  GyroSample g{{1.0 * kDeg, -2.0 * kDeg, 0.0}, GyroRange::Dps250, {true, false, false, false}, 240};
  EXPECT_EQ(formatFrameText(encode(g)), "291#8300FAFE000031F0");
  const auto d = decodeAs<GyroSample>("291#8300FAFE000031F0");
  EXPECT_EQ(d.range, GyroRange::Dps250);
  EXPECT_NEAR(d.omega_S_radps[0], 131.0 / 131.2 * kDeg, 1e-12);
  EXPECT_NEAR(d.omega_S_radps[1], -262.0 / 131.2 * kDeg, 1e-12);
}

TEST(ProtocolGolden, GyroAt125dpsUsesJnanamSensitivity) {
  // 262.4 LSB/(deg/s) (JNANAM "Gyroscope"): 262 counts = 0.99848 deg/s.
  const auto d = decodeAs<GyroSample>("291#0601000000004101");
  EXPECT_EQ(d.range, GyroRange::Dps125);
  EXPECT_NEAR(d.omega_S_radps[0], 262.0 / 262.4 * kDeg, 1e-12);
}

TEST(ProtocolGolden, DetumbleTriggerNeedsWiderRange) {
  // JNANAM "Triggers": 2.72 rad/s must be representable; +-125 deg/s (2.18 rad/s) is not enough.
  EXPECT_LT(gyroFullScale_radps(GyroRange::Dps125), 2.72);
  EXPECT_EQ(smallestGyroRangeFor(2.72), GyroRange::Dps250);
  EXPECT_EQ(smallestGyroRangeFor(0.1), GyroRange::Dps125);
  EXPECT_EQ(smallestGyroRangeFor(100.0), GyroRange::Dps2000);
}

TEST(ProtocolGolden, ImuTemperature) {
  // 25 degC = 298.15 K; (298.15 - 296.15) / 0.002 = 1000 counts.
  EXPECT_EQ(formatFrameText(encode(ImuTemperature{298.15, {true, false, false, false}, 1})), "391#E8030101");
  EXPECT_NEAR(decodeAs<ImuTemperature>("391#E8030101").temperature_K, 298.15, 1e-9);
}

TEST(ProtocolGolden, SunSensorGroupPacking) {
  // 100 uA -> 800 (0x320), 0, 511.75 uA -> 4094 (0xFFE), unavailable -> 0xFFF; 12-bit Intel packing.
  SunSensorGroup g{0, {100e-6, 0.0, 511.75e-6, std::nullopt}, {true, false, false, false}, 10};
  EXPECT_EQ(formatFrameText(encode(g)), "192#200300FEFFFF010A");
  const auto d = decodeAs<SunSensorGroup>("192#200300FEFFFF010A");
  ASSERT_TRUE(d.current[0] && d.current[1] && d.current[2]);
  EXPECT_NEAR(*d.current[0], 100e-6, 1e-12);
  EXPECT_NEAR(*d.current[2], 511.75e-6, 1e-12);
  EXPECT_FALSE(d.current[3].has_value());
  EXPECT_EQ(decodeAs<SunSensorGroup>("392#200300FEFFFF010A").group, 2);
}

TEST(ProtocolGolden, Battery) {
  BatteryState b{7.4, -0.5, 0.8, 293.15, {true, false, false}, 3};
  EXPECT_EQ(formatFrameText(encode(b)), "492#E81C0CFEA0140103");
  const auto d = decodeAs<BatteryState>("492#E81C0CFEA0140103");
  EXPECT_NEAR(d.voltage_V, 7.4, 1e-9);
  EXPECT_NEAR(d.current_A, -0.5, 1e-9);
  EXPECT_NEAR(d.stateOfCharge, 0.8, 1e-9);
  EXPECT_NEAR(d.temperature_K, 293.15, 1e-9);
}

TEST(ProtocolGolden, GnssAxis) {
  // 6778137.00 m = 677'813'700 cm (0x28669DC4); -1234.567 m/s = -1'234'567 mm/s (int24 0xED2979).
  GnssAxisState a{Axis::X, 6'778'137.0, -1234.567, true, 5};
  EXPECT_EQ(formatFrameText(encode(a)), "194#C49D66287929ED51");
  const auto d = decodeAs<GnssAxisState>("194#C49D66287929ED51");
  EXPECT_NEAR(d.position_m, 6'778'137.0, 1e-6);
  EXPECT_NEAR(d.velocity_mps, -1234.567, 1e-9);
  EXPECT_TRUE(d.fixValid);
  EXPECT_EQ(d.fixSequence, 5);
}

TEST(ProtocolGolden, MtqCommand) {
  MtqCommand c{{0.5, -0.25, 1.0}, {true, true, true}, 42};
  EXPECT_EQ(formatFrameText(encode(c)), "213#88133CF61027072A");
  EXPECT_EQ(decodeAs<MtqCommand>("213#88133CF61027072A"), c);
}

TEST(ProtocolGolden, AdcsTelemetry) {
  EXPECT_EQ(formatFrameText(encode(AdcsAttitudeEstimate{{1.0, 0.0, 0.0, 0.0}})), "190#FF7F000000000000");
  AdcsRateEstimate r{{0.01, -0.02, 0.0001}, AdcsMode::Nominal, true, true, false, 9};
  EXPECT_EQ(formatFrameText(encode(r)), "290#640038FF01001A09");
  const auto d = decodeAs<AdcsRateEstimate>("290#640038FF01001A09");
  EXPECT_EQ(d.mode, AdcsMode::Nominal);
  EXPECT_TRUE(d.eclipse);
  EXPECT_TRUE(d.estimateValid);
  EXPECT_NEAR(d.omega_BI_B_radps[1], -0.02, 1e-12);
  EXPECT_EQ(formatFrameText(encode(AdcsFaultCounters{1, 2, 3, 4, 5, 6, 7, 8})), "1D0#0102030405060708");
}

TEST(ProtocolGolden, AdcsResidualDipole) {
  // 0.048 / 2e-5 = 2400 = 0x0960, -0.051 -> -2550 = 0xF60A; byte 6 = enabled | active << 1 | 12 << 2 = 0x33.
  const AdcsResidualDipole r{{0.048, -0.051, 0.0}, true, true, 0.0012, 9};
  EXPECT_EQ(formatFrameText(encode(r)), "3D0#60090AF600003309");
  const auto d = decodeAs<AdcsResidualDipole>("3D0#60090AF600003309");
  EXPECT_NEAR(d.dipole_B_Am2[0], 0.048, 1e-12);
  EXPECT_NEAR(d.dipole_B_Am2[1], -0.051, 1e-12);
  EXPECT_TRUE(d.estimationEnabled);
  EXPECT_TRUE(d.estimateActive);
  EXPECT_NEAR(d.sigma_Am2, 0.0012, 1e-12);
  EXPECT_EQ(d.syncCounter, 9);
  // Estimation off: m_hat, no estimate, sigma at its top code 63 (0xFC).
  EXPECT_EQ(formatFrameText(encode(AdcsResidualDipole{{0.048, 0.051, 0.047}, false, false, std::nan(""), 10})),
            "3D0#6009F6092E09FC0A");
}

}  // namespace
}  // namespace adcs::protocol
