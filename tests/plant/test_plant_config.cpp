// TOML loaders: the two spacecraft files, scenario defaults and overrides, errors that name the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "adcs/plant/config_loader.hpp"
#include "adcs/plant/plant.hpp"

namespace adcs::plant {
namespace {

const std::filesystem::path kDir = ADCS_SPACECRAFT_DIR;

tl::expected<PlantConfig, ConfigError> scenario(std::string_view text) {
  auto t = parseToml(text, "test.toml");
  if (!t) return tl::unexpected(t.error());
  return loadPlantScenario(*t, kDir);
}

TEST(PlantConfigLoader, JnanamFile) {
  auto s = loadSpacecraftFile(kDir / "jnanam.toml");
  ASSERT_TRUE(s) << s.error().message();
  EXPECT_EQ(s->name, "jnanam");
  EXPECT_DOUBLE_EQ(s->mass.mass_kg, 1.3);
  EXPECT_NEAR(s->mass.inertia_B_kgm2(0, 0), 1.3 * 0.01 / 6.0, 1e-15);  // homogeneous 1U cube
  EXPECT_TRUE(s->geometry.geometricCentreFromCom_B_m().isZero());
  ASSERT_EQ(s->actuators.coils.size(), 3U);
  EXPECT_EQ(s->actuators.coils[0].kind, CoilKind::Rod);
  EXPECT_EQ(s->actuators.coils[2].kind, CoilKind::AirCoil);
  EXPECT_EQ(s->actuators.coils[2].axis, 2);
  EXPECT_EQ(s->actuators.coils[2].turns, 325);
  EXPECT_EQ(s->sensors.sunSensor.photodiodesPerPanel, 2);
  EXPECT_NEAR(s->sensors.gyroscope.arwDensity_radpsPerRtHz, 0.007 * 3.141592653589793 / 180.0, 1e-15);
  EXPECT_TRUE(s->disturbances.residualDipoleConst_B_Am2.isApprox(Eigen::Vector3d(0.048, 0.051, 0.047)));
}

TEST(PlantConfigLoader, PegasusFile) {
  auto s = loadSpacecraftFile(kDir / "pegasus.toml");
  ASSERT_TRUE(s) << s.error().message();
  EXPECT_DOUBLE_EQ(s->mass.mass_kg, 1.622);
  EXPECT_DOUBLE_EQ(s->mass.inertia_B_kgm2(1, 2), -40.55e-6);
  EXPECT_DOUBLE_EQ(s->mass.inertia_B_kgm2(2, 1), -40.55e-6);
  EXPECT_DOUBLE_EQ(s->mass.inertia_B_kgm2(0, 1), -2.43e-6);
  EXPECT_TRUE(s->geometry.geometricCentreFromCom_B_m().isApprox(Eigen::Vector3d(-0.003, -0.0005, -0.0005)));
  EXPECT_EQ(s->actuators.coils.size(), 5U);
  EXPECT_DOUBLE_EQ(s->environment.earthMass_kg, 5.974e24);
}

TEST(PlantConfigLoader, EmptyScenarioIsJnanamWithTleEpoch) {
  auto c = scenario("");
  ASSERT_TRUE(c) << c.error().message();
  EXPECT_EQ(c->spacecraft.name, "jnanam");
  EXPECT_EQ(c->orbit.kind, OrbitConfig::Kind::Tle);
  EXPECT_EQ(c->epoch.year, 2023);
  EXPECT_EQ(c->epoch.month, 7);
  EXPECT_EQ(c->epoch.day, 2);  // day 183 of 2023
  EXPECT_EQ(c->epoch.hour, 0);
  EXPECT_EQ(c->integration.step_ns, 10'000'000);
  EXPECT_EQ(c->integration.controlPeriod_ns, 100'000'000);
}

TEST(PlantConfigLoader, PegasusScenarioCircularOrbit) {
  auto c = scenario("[spacecraft]\nname = \"pegasus\"\n");
  ASSERT_TRUE(c) << c.error().message();
  EXPECT_EQ(c->orbit.kind, OrbitConfig::Kind::Circular);
  EXPECT_DOUBLE_EQ(c->orbit.circular.altitude_m, 450e3);
  EXPECT_NEAR(c->orbit.circular.inclination_rad, 98.0 * 3.141592653589793 / 180.0, 1e-15);
  EXPECT_EQ(c->epoch.year, 2016);
  EXPECT_EQ(c->epoch.hour, 20);
  EXPECT_EQ(c->epoch.minute, 15);
}

TEST(PlantConfigLoader, FullScenario) {
  auto c = scenario(R"(
[run]
duration_s = 100          # not ours: ignored here
[spacecraft]
name = "jnanam"
[epoch]
utc = 2024-03-20T03:06:00Z
[initial]
q_BI = [0.0, 1.0, 0.0, 0.0]
omega_BI_B_dps = [30.0, -30.0, 30.0]
[integration]
step_ms = 5
control_period_ms = 100
[models]
aerodynamic = false
sensor_noise = false
[disturbances]
drag_coefficient = 2.2
[sensors.gyroscope]
range_dps = 500
[sensors.battery]
profile = [[0.0, 0.8], [600.0, 0.1]]
[[faults.sensor]]
sensor = "gyroscope"
kind = "offset"
start_s = 10.0
end_s = 20.0
value = [0.01, 0.0, 0.0]
[[faults.sensor]]
sensor = "sun"
kind = "off"
panel = "-Z"
[[faults.actuator]]
coil = "rod-x"
kind = "stuck"
duty = 0.5
start_s = 5.0
[seed]
plant = 42
)");
  ASSERT_TRUE(c) << c.error().message();
  EXPECT_EQ(c->epoch.year, 2024);
  EXPECT_EQ(c->epoch.minute, 6);
  EXPECT_TRUE(c->initial.q_BI.isApprox(Quat(0, 1, 0, 0)));
  EXPECT_NEAR(c->initial.omega_BI_B_radps.x(), 30.0 * 3.141592653589793 / 180.0, 1e-15);
  EXPECT_EQ(c->integration.step_ns, 5'000'000);
  EXPECT_FALSE(c->models.aerodynamic);
  EXPECT_TRUE(c->models.gravityGradient);
  EXPECT_FALSE(c->models.sensorNoise);
  EXPECT_DOUBLE_EQ(c->spacecraft.disturbances.dragCoefficient, 2.2);
  EXPECT_DOUBLE_EQ(c->spacecraft.disturbances.srpReflectionCoefficient, 0.6);  // untouched key kept
  EXPECT_EQ(c->spacecraft.sensors.gyroscope.range, GyroRange::Dps500);
  EXPECT_EQ(c->spacecraft.sensors.battery.profile.size(), 2U);
  ASSERT_EQ(c->sensorFaults.size(), 2U);
  EXPECT_EQ(c->sensorFaults[0].kind, SensorFaultKind::Offset);
  EXPECT_DOUBLE_EQ(c->sensorFaults[0].value.x(), 0.01);
  EXPECT_EQ(c->sensorFaults[1].panel, 5);
  ASSERT_EQ(c->actuatorFaults.size(), 1U);
  EXPECT_EQ(c->actuatorFaults[0].coil, 0);
  EXPECT_EQ(c->actuatorFaults[0].stuckDuty.value_or(0.0), 0.5);
  EXPECT_EQ(c->seed, 42U);
}

struct BadCase {
  const char* text;
  const char* key;
  const char* reasonContains;
};

class PlantConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(PlantConfigErrors, NameTheKeyAndReason) {
  const BadCase& b = GetParam();
  auto c = scenario(b.text);
  ASSERT_FALSE(c) << b.text;
  EXPECT_EQ(c.error().key, b.key) << c.error().message();
  EXPECT_NE(c.error().reason.find(b.reasonContains), std::string::npos) << c.error().message();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlantConfigErrors,
    ::testing::Values(
        BadCase{"[models]\ngravity_gradiant = true\n", "models.gravity_gradiant", "unknown key"},
        BadCase{"[sensors.magnetometer]\nbogus = 1\n", "sensors.magnetometer.bogus", "unknown key"},
        BadCase{"[sensors.imu]\nx = 1\n", "sensors.imu", "unknown key"},
        BadCase{"[models]\naerodynamic = 1\n", "models.aerodynamic", "true or false"},
        BadCase{"[initial]\nq_BI = [1.0, 0.0, 0.0]\n", "initial.q_BI", "4 numbers"},
        BadCase{"[initial]\nq_BI = [2.0, 0.0, 0.0, 0.0]\n", "initial.q_BI", "unit quaternion"},
        BadCase{"[sensors.gyroscope]\nrange_dps = 300\n", "sensors.gyroscope.range_dps", "125, 250"},
        BadCase{"[integration]\nstep_ms = 0\n", "integration.step_ms", "must be"},
        BadCase{"[spacecraft]\nname = \"nosuch\"\n", "spacecraft", "cannot read"},
        BadCase{"[orbit]\nkind = \"circular\"\naltitude_km = 450\n", "epoch.utc", "required"},
        BadCase{"[orbit]\nkind = \"tle\"\nline1 = \"1 x\"\nline2 = \"2 y\"\n", "orbit.line1", ""},
        BadCase{"[orbit]\nkind = \"keplerian\"\n", "orbit.kind", "tle"},
        BadCase{"[[faults.sensor]]\nsensor = \"gyroscope\"\nkind = \"melted\"\n", "faults.sensor[0].kind", "must be"},
        BadCase{"[[faults.sensor]]\nsensor = \"gyroscope\"\nkind = \"offset\"\n", "faults.sensor[0].value", "required"},
        BadCase{"[[faults.actuator]]\ncoil = \"rod-q\"\nkind = \"open\"\n", "faults.actuator[0].coil", "no coil"},
        BadCase{"[[faults.actuator]]\ncoil = 7\nkind = \"open\"\n", "faults.actuator[0].coil", "no such coil"},
        BadCase{"[disturbances]\nsrp_reflection_coefficient = 1.5\n", "disturbances.srp_reflection_coefficient", "[0, 1]"},
        BadCase{"[actuators]\npwm_frequency_Hz = -1.0\n", "actuators.pwm_frequency_Hz", "> 0"},
        BadCase{"[seed]\nplant = \"x\"\n", "seed.plant", "integer"},
        BadCase{"models = 3\n", "models", "table"}));

TEST(PlantConfigLoader, SyntaxErrorCarriesLine) {
  auto c = scenario("[models]\naerodynamic = \n");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().reason.find("test.toml:2"), std::string::npos) << c.error().message();
}

TEST(PlantConfigLoader, ValidateRejectsNonPhysicalInertia) {
  auto s = loadSpacecraftFile(kDir / "jnanam.toml");
  ASSERT_TRUE(s);
  PlantConfig c;
  c.spacecraft = *s;
  c.spacecraft.mass.inertia_B_kgm2 = Eigen::Vector3d(1e-3, 1e-3, 3e-3).asDiagonal();  // 1 + 1 < 3
  auto v = validate(c);
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().key, "mass.inertia_kg_m2");
  c.spacecraft.mass.inertia_B_kgm2(0, 1) = 1e-4;
  EXPECT_EQ(validate(c).error().reason, "must be symmetric");
}

TEST(PlantConfigLoader, ScenarioFileAndSpacecraftFileKey) {
  const auto tmp = std::filesystem::temp_directory_path() / "adcs_plant_test_scenario.toml";
  {
    std::ofstream out(tmp);
    out << "[spacecraft]\nfile = \"" << (kDir / "pegasus.toml").string() << "\"\n[seed]\nplant = 3\n";
  }
  // A relative spacecraft file is found next to the scenario file.
  const auto dir = std::filesystem::temp_directory_path() / "adcs_plant_test_dir";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kDir / "pegasus.toml", dir / "craft.toml", std::filesystem::copy_options::overwrite_existing);
  {
    std::ofstream out(dir / "s.toml");
    out << "[spacecraft]\nfile = \"craft.toml\"\n";
  }
  auto rel = loadPlantScenarioFile(dir / "s.toml");
  ASSERT_TRUE(rel) << rel.error().message();
  EXPECT_EQ(rel->spacecraft.name, "pegasus");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(gyroRangeFromDps(500.0), GyroRange::Dps500);
  EXPECT_FALSE(gyroRangeFromDps(300.0).has_value());
  auto c = loadPlantScenarioFile(tmp);
  ASSERT_TRUE(c) << c.error().message();
  EXPECT_EQ(c->spacecraft.name, "pegasus");
  EXPECT_EQ(c->seed, 3U);
  std::filesystem::remove(tmp);
  EXPECT_FALSE(loadPlantScenarioFile(tmp));
}

}  // namespace
}  // namespace adcs::plant
