// Magnetorquer model against JNANAM eq. 87-90 and Pegasus table 4.6, with the seeds' numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/plant/actuators.hpp"
#include "adcs/plant/config_loader.hpp"

namespace adcs::plant {
namespace {

SpacecraftConfig load(const char* name) {
  auto s = loadSpacecraftFile(std::filesystem::path(ADCS_SPACECRAFT_DIR) / (std::string(name) + ".toml"));
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message());
  return s.value_or(SpacecraftConfig{});
}

// eq. 87 rod rule: mu_t = 0.3 (60 / 13.89)^1.5 = 2.6934.
TEST(PlantActuators, JnanamRodCoreGainAndDipolePerAmp) {
  const SpacecraftConfig s = load("jnanam");
  ASSERT_EQ(s.actuators.coils.size(), 3U);
  const CoilConfig& rod = s.actuators.coils[0];
  EXPECT_NEAR(coilCoreGain(rod), 2.6934, 1e-4);
  EXPECT_NEAR(coilDipolePerAmp(rod), 2.6934 * 700 * 1.51e-4, 1e-4);   // 0.2847 A m^2 / A
  EXPECT_DOUBLE_EQ(coilCoreGain(s.actuators.coils[2]), 1.0);            // air coil: mu_t = 1
  EXPECT_NEAR(coilDipolePerAmp(s.actuators.coils[2]), 325 * 8.5e-3, 1e-12);
}

// The documented inconsistency: the 400 mA rating gives only 0.114 A m^2 on a rod (< 0.3 A m^2), while
// V/R = 1.22 A. The plant drives V/R, clips at m_max and flags the rating.
TEST(PlantActuators, JnanamRodFullDutySaturatesAndIsOverRated) {
  const SpacecraftConfig s = load("jnanam");
  const CoilConfig& rod = s.actuators.coils[0];
  const CoilOutput full = coilOutput(rod, 1.0, 1e-3);
  EXPECT_NEAR(full.current_A, 3.3 / 2.7, 1e-12);       // eq. 89
  EXPECT_NEAR(full.power_W, 3.3 * 3.3 / 2.7, 1e-12);   // eq. 90
  EXPECT_TRUE(full.saturated);
  EXPECT_DOUBLE_EQ(full.dipole_Am2, 0.3);
  EXPECT_TRUE(full.overRated);
  // Half duty: 0.611 A -> 0.174 A m^2, linear, not saturated; negative duty reverses the dipole.
  const CoilOutput half = coilOutput(rod, -0.5, 1e-3);
  EXPECT_NEAR(half.current_A, -0.5 * 3.3 / 2.7, 1e-12);
  EXPECT_NEAR(half.dipole_Am2, -0.5 * 3.3 / 2.7 * coilDipolePerAmp(rod), 1e-12);
  EXPECT_FALSE(half.saturated);
  EXPECT_NEAR(half.power_W, 0.5 * 3.3 * 3.3 / 2.7, 1e-12);
  EXPECT_NEAR(0.4 * coilDipolePerAmp(rod), 0.114, 0.001);
}

TEST(PlantActuators, JnanamAirCoilSaturatesAt033) {
  const SpacecraftConfig s = load("jnanam");
  const CoilConfig& coil = s.actuators.coils[2];
  const CoilOutput full = coilOutput(coil, 1.0, 1e-3);
  EXPECT_NEAR(full.current_A, 3.3 / 12.9, 1e-12);
  EXPECT_DOUBLE_EQ(full.dipole_Am2, 0.33);
  const CoilOutput low = coilOutput(coil, 0.2, 1e-3);
  EXPECT_NEAR(low.dipole_Am2, 0.2 * 3.3 / 12.9 * 325 * 8.5e-3, 1e-12);
  EXPECT_FALSE(coilOutput(coil, 0.0, 1e-3).dipole_Am2 != 0.0);
}

// Pegasus table 4.6: 100 mA at full duty -> m_x = 81 * 4971 mm^2 * 0.1 A, m_y (one coil) = 130 * 5313 mm^2 * 0.1 A.
TEST(PlantActuators, PegasusPcbCoils) {
  const SpacecraftConfig s = load("pegasus");
  ASSERT_EQ(s.actuators.coils.size(), 5U);
  const CoilOutput x = coilOutput(s.actuators.coils[0], 1.0, 1e-3);
  EXPECT_NEAR(x.current_A, 0.1, 1e-12);
  EXPECT_NEAR(x.dipole_Am2, 81 * 4971e-6 * 0.1, 1e-9);
  EXPECT_NEAR(x.power_W, 0.5, 1e-12);
  const CoilOutput y = coilOutput(s.actuators.coils[1], 1.0, 1e-3);
  EXPECT_NEAR(y.dipole_Am2, 130 * 5313e-6 * 0.1, 1e-9);
  EXPECT_FALSE(y.overRated);
  int onY = 0;
  for (const auto& c : s.actuators.coils) onY += c.axis == 1 ? 1 : 0;
  EXPECT_EQ(onY, 2);  // +y and -y coils on the same channel
}

// RL rise: with tau = L/R comparable to the PWM period the average current falls below d V/R by
// tau/T (1 - exp(-dT/tau)); the L -> 0 limit recovers d V/R.
TEST(PlantActuators, RlRiseWithinPwmPeriod) {
  CoilConfig c;
  c.kind = CoilKind::AirCoil;
  c.turns = 100;
  c.area_m2 = 0.01;
  c.resistance_Ohm = 10.0;
  c.inductance_H = 1e-3;  // tau = 100 us
  c.supplyVoltage_V = 5.0;
  const double T = 1e-3, d = 0.3, tau = 1e-4;
  const CoilOutput o = coilOutput(c, d, T);
  const double expected = 0.5 * (d - tau / T * (1.0 - std::exp(-d * T / tau)));
  EXPECT_NEAR(o.current_A, expected, 1e-12);
  EXPECT_NEAR(o.peakCurrent_A, 0.5 * (1.0 - std::exp(-3.0)), 1e-12);
  EXPECT_LT(o.current_A, 0.5 * d);
  c.inductance_H = 1e-12;
  EXPECT_NEAR(coilOutput(c, d, T).current_A, 0.5 * d, 1e-8);
}

}  // namespace
}  // namespace adcs::plant
