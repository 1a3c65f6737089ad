// The whole plant: astro-backed environment, determinism, actuation sign chain, faults, sensors vs truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "adcs/astro/frames.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/igrf.hpp"
#include "adcs/astro/time.hpp"
#include "adcs/plant/config_loader.hpp"
#include "adcs/plant/disturbances.hpp"
#include "adcs/plant/plant.hpp"

namespace adcs::plant {
namespace {
constexpr double kDeg = 0.017453292519943295;
const std::filesystem::path kDir = ADCS_SPACECRAFT_DIR;

PlantConfig config(std::string_view text) {
  auto t = parseToml(text, "test.toml");
  EXPECT_TRUE(t);
  auto c = loadPlantScenario(*t, kDir);
  EXPECT_TRUE(c) << (c ? "" : c.error().message());
  return c.value_or(PlantConfig{});
}

Plant make(const PlantConfig& c) {
  auto p = Plant::create(c);
  EXPECT_TRUE(p) << (p ? "" : p.error().message());
  return std::move(p.value());
}

bool bitEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
bool bitEqual(const Quat& a, const Quat& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 4) == 0; }

MtqCommand cmdAt(int k) {
  MtqCommand c;
  c.duty = {0.6 * std::sin(0.01 * k), -0.4 * std::cos(0.013 * k), 0.3};
  c.enableMask = 0x7;
  return c;
}

TEST(PlantPlant, JnanamDefaultEnvironmentIsPlausible) {
  Plant p = make(config(""));
  const Truth& t = p.truth();
  EXPECT_NEAR(t.altitude_m, 500e3, 25e3);                  // SSO TLE ~500 km
  EXPECT_NEAR(t.v_I_mps.norm(), 7.6e3, 0.1e3);
  EXPECT_GT(t.magField_I_T.norm(), 15e-6);
  EXPECT_LT(t.magField_I_T.norm(), 65e-6);
  EXPECT_NEAR(t.sunDir_I.norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.r_E_m.norm(), t.r_I_m.norm(), 1e-6);
  EXPECT_NEAR(t.julianDateUtc, 2460127.5, 1e-9);            // 2023-07-02 00:00 UTC
  // TEME -> ECEF velocity: |v_E_mps| differs from |v_I_mps| by about omega_E r.
  EXPECT_LT(std::abs(t.v_E_mps.norm() - t.v_I_mps.norm()), 7.3e-5 * t.r_I_m.norm() + 1.0);
}

// ECEF truth against astro's own TEME -> ECEF conversions at the same instant.
TEST(PlantPlant, EcefTruthMatchesAstroFrames) {
  Plant p = make(config(""));
  for (int k = 0; k < 37; ++k) p.advance(MtqCommand{});
  const Truth& t = p.truth();
  const double gmst = astro::gmstRad(t.julianDateUtc);
  EXPECT_LT((t.r_E_m - astro::ecefFromTemePosition(t.r_I_m, gmst)).norm(), 1e-3);
  EXPECT_LT((t.v_E_mps - astro::ecefFromTemeVelocity(t.r_I_m, t.v_I_mps, gmst)).norm(), 1e-6);
  // And the field against IGRF evaluated directly in ECEF.
  const auto year = astro::decimalYear(astro::JulianDate{2460127.5, 0.0});
  const auto coeffs = astro::IgrfModel::builtin().coefficientsAt(*year);
  const auto bE = coeffs->fieldEcef(t.r_E_m);
  EXPECT_LT((astro::dcmEcefFromTeme(gmst).transpose() * *bE - t.magField_I_T).norm(), 1e-12 + 1e-6 * bE->norm());
}

TEST(PlantPlant, BitIdenticalRerunAndSeedMatters) {
  PlantConfig c = config("[initial]\nomega_BI_B_dps = [3.0, -2.0, 1.0]\n");
  Plant a = make(c), b = make(c);
  c.seed = 99;
  Plant d = make(c);
  bool sensorsDiffer = false;
  for (int k = 0; k < 600; ++k) {
    a.advance(cmdAt(k));
    b.advance(cmdAt(k));
    d.advance(cmdAt(k));
    sensorsDiffer = sensorsDiffer || a.sensors().gyroscope.raw != d.sensors().gyroscope.raw;
  }
  EXPECT_TRUE(bitEqual(a.truth().q_BI, b.truth().q_BI));
  EXPECT_TRUE(bitEqual(a.truth().omega_BI_B_radps, b.truth().omega_BI_B_radps));
  EXPECT_TRUE(bitEqual(a.truth().r_I_m, b.truth().r_I_m));
  EXPECT_TRUE(bitEqual(a.truth().torques.noise_B_Nm, b.truth().torques.noise_B_Nm));
  EXPECT_EQ(a.sensors().magnetometer.raw, b.sensors().magnetometer.raw);
  EXPECT_EQ(a.sensors().gyroscope.raw, b.sensors().gyroscope.raw);
  EXPECT_EQ(a.sensors().sunSensor.current_A, b.sensors().sunSensor.current_A);
  EXPECT_TRUE(sensorsDiffer);
  EXPECT_FALSE(bitEqual(a.truth().omega_BI_B_radps, d.truth().omega_BI_B_radps));  // torque noise and m_var differ
  // A copy continues bit-identically.
  Plant e = a;
  a.advance(cmdAt(1));
  e.advance(cmdAt(1));
  EXPECT_TRUE(bitEqual(a.truth().q_BI, e.truth().q_BI));
  EXPECT_EQ(a.sensors().gyroscope.raw, e.sensors().gyroscope.raw);
}

// The environment is sampled per control period, so 10 x advance(100 ms) and advance(1 s) give the same truth.
TEST(PlantPlant, TruthIndependentOfAdvanceSplitting) {
  const PlantConfig c = config("[initial]\nomega_BI_B_dps = [1.0, 2.0, 3.0]\n");
  Plant a = make(c), b = make(c);
  for (int k = 0; k < 10; ++k) a.advance(cmdAt(0));
  b.advance(1'000'000'000, cmdAt(0));
  EXPECT_TRUE(bitEqual(a.truth().q_BI, b.truth().q_BI));
  EXPECT_TRUE(bitEqual(a.truth().omega_BI_B_radps, b.truth().omega_BI_B_radps));
  EXPECT_EQ(a.truth().t_ns, 1'000'000'000);
}

TEST(PlantPlant, TorqueFreePlantConservesEnergy) {
  const PlantConfig c = config(R"(
[spacecraft]
name = "pegasus"
[initial]
omega_BI_B_dps = [5.0, -5.0, 5.0]
[models]
gravity_gradient = false
aerodynamic = false
solar_pressure = false
residual_dipole = false
torque_noise = false
magnetorquers = false
)");
  Plant p = make(c);
  const double e0 = p.truth().kineticEnergy_J;
  const Eigen::Vector3d h0 = p.truth().angularMomentum_I_Nms;
  for (int k = 0; k < 3000; ++k) p.advance(cmdAt(k));
  EXPECT_NEAR(p.truth().kineticEnergy_J / e0, 1.0, 1e-10);
  EXPECT_LT((p.truth().angularMomentum_I_Nms - h0).norm() / h0.norm(), 1e-9);
}

// The logged torques are the seed equations evaluated on the logged truth.
TEST(PlantPlant, LoggedTorquesMatchModels) {
  const PlantConfig c = config("[spacecraft]\nname = \"pegasus\"\n[initial]\nq_BI = [0.8, 0.2, -0.4, 0.4]\n");
  Plant p = make(c);
  MtqCommand cmd;
  cmd.duty = {0.5, -0.5, 0.25};
  cmd.enableMask = 0x7;
  p.advance(10'000'000, cmd);  // one substep: torques logged at its start
  const Truth& t = p.truth();
  // Magnetorquer: Pegasus 2.26 with the commanded dipole (x coil 81 turns; y, z two coils each).
  const Eigen::Vector3d m(0.5 * 0.1 * 81 * 4971e-6, -0.5 * 0.1 * 2 * 130 * 5313e-6, 0.25 * 0.1 * 2 * 130 * 5313e-6);
  EXPECT_TRUE(t.dipole_B_Am2.isApprox(m, 1e-12));
  EXPECT_NEAR(t.totalCoilPower_W, 5.0 * 0.1 * (0.5 + 2 * 0.5 + 2 * 0.25), 1e-12);  // eq. 89-90
  // The logged torque is m x b at the substep start; b_B_T changes little in 10 ms.
  EXPECT_LT((t.torques.magnetorquer_B_Nm - m.cross(t.magField_B_T)).norm(), 1e-3 * t.torques.magnetorquer_B_Nm.norm());
  // Gravity gradient, J eq. 56 with table 4.1's tensor and table 4.3's mu on the logged state.
  const Eigen::Vector3d nadir_B = -(dcmFromQuat(t.q_BI) * t.r_I_m).normalized();
  const Eigen::Vector3d expectedGg = gravityGradientTorque(6.67384e-11 * 5.974e24, nadir_B, t.r_I_m.norm(), c.spacecraft.mass.inertia_B_kgm2);
  EXPECT_LT((t.torques.gravityGradient_B_Nm - expectedGg).norm(), 1e-3 * expectedGg.norm());
  // Gravity gradient magnitude scale: 3 w0^2 dJ ~ 3 * 1.2e-6 * 5.6e-3 = 2e-8 N m at most.
  EXPECT_LT(t.torques.gravityGradient_B_Nm.norm(), 2.1e-8);
  EXPECT_GT(t.torques.gravityGradient_B_Nm.norm(), 0.0);
  EXPECT_GT(t.torques.aerodynamic_B_Nm.norm(), 0.0);
  // Aerodynamic: for a box the per-face sum of eq. 2.25 reduces to (c_geo - c_m) x F_total with
  // F_total = -1/2 rho Cd |v| v A_proj (A_proj = sum of A cos(theta) over the faces in the flow).
  const Eigen::Vector3d v_B = dcmFromQuat(t.q_BI) * t.v_I_mps;
  const Eigen::Vector3d vHat = v_B.normalized();
  const double aProj = 0.01 * std::abs(vHat.x()) + 0.0227 * (std::abs(vHat.y()) + std::abs(vHat.z()));
  const Eigen::Vector3d force = -0.5 * t.atmosphereDensity_kg_m3 * 2.0 * v_B.norm() * v_B * aProj;
  const Eigen::Vector3d expectedAero = Eigen::Vector3d(-0.003, -0.0005, -0.0005).cross(force);
  EXPECT_LT((t.torques.aerodynamic_B_Nm - expectedAero).norm(), 1e-3 * expectedAero.norm());
}

// B-dot (m = -k db/dt) through the plant's duty interface must remove energy: this pins the whole sign
// chain duty -> dipole -> m x b -> Euler -> kinematics -> measured field.
TEST(PlantPlant, BdotThroughDutyInterfaceDetumbles) {
  const PlantConfig c = config(R"(
[initial]
omega_BI_B_dps = [5.0, -5.0, 5.0]
[models]
sensor_noise = false
residual_dipole = false   # its compass pendulum (0.085 A m^2) would hold ~0.06 rad/s for hours
[integration]
step_ms = 50              # 2 substeps per period: plenty at 0.15 rad/s, 5x cheaper
)");
  const auto run = [&](double gain, int periods) {
    Plant p = make(c);
    Eigen::Vector3d bPrev = p.sensors().magnetometer.field_T;
    MtqCommand cmd;
    cmd.enableMask = 0x7;
    for (int k = 0; k < periods; ++k) {
      p.advance(cmd);
      const Eigen::Vector3d b = p.sensors().magnetometer.field_T;
      const Eigen::Vector3d bDot = (b - bPrev) / 0.1;
      bPrev = b;
      for (int i = 0; i < 3; ++i) cmd.duty[static_cast<std::size_t>(i)] = std::clamp(-gain * bDot[i], -1.0, 1.0);
    }
    return p.truth().omega_BI_B_radps.norm();
  };
  const double w0 = 5.0 * std::sqrt(3.0) * kDeg;
  // B-dot removes energy: over one orbit (5545 s, Variables Table) |w| falls below a third (the rate
  // component along b only damps as the field turns, so this is slow); the reversed law pumps it in.
  EXPECT_LT(run(1e5, 55450), 0.35 * w0);
  EXPECT_GT(run(-1e5, 5000), 3.0 * w0);
}

TEST(PlantPlant, SensorsMatchTruthWithoutNoise) {
  Plant p = make(config("[initial]\nomega_BI_B_dps = [1.0, -2.0, 0.5]\n[models]\nsensor_noise = false\n"));
  MtqCommand off;
  for (int k = 0; k < 5; ++k) p.advance(off);
  const Truth& t = p.truth();
  const SensorReadings& s = p.sensors();
  EXPECT_EQ(s.t_ns, t.t_ns);
  EXPECT_TRUE(s.magnetometer.valid);
  // Sensitivity drift at the board temperature is the only remaining error: 1e-4/K * |dT| * |b|.
  const double drift = 1e-4 * std::abs(t.temperature_K - 298.15) * t.magField_B_T.norm();
  EXPECT_LT((s.magnetometer.field_T - t.magField_B_T).cwiseAbs().maxCoeff(), 0.15e-6 + drift + 1e-12);
  EXPECT_LT((s.gyroscope.rate_radps - t.omega_BI_B_radps).cwiseAbs().maxCoeff(), 0.5 * kDeg / 262.4 + 2e-4 * 10.0 * t.omega_BI_B_radps.norm());
  EXPECT_TRUE(bitEqual(s.gnss.r_E_m, t.r_E_m));
  EXPECT_NEAR(s.temperature.temperature_K, t.temperature_K, 0.001);
  EXPECT_DOUBLE_EQ(s.battery.stateOfCharge, 0.9);
}

TEST(PlantPlant, EclipseOverPegasusOrbit) {
  // Coarse integration step: only the orbit and the shadow matter here (keeps sanitizer builds quick).
  Plant p = make(config("[spacecraft]\nname = \"pegasus\"\n[models]\nsensor_noise = false\n"
                        "[integration]\nstep_ms = 100\ncontrol_period_ms = 1000\n"));
  double minFrac = 1.0, maxFrac = 0.0;
  bool penumbra = false, darkSensors = true;
  MtqCommand off;
  for (int k = 0; k < 5606; ++k) {  // one orbit in 1 s steps
    p.advance(1'000'000'000, off);
    const double f = p.truth().sunFraction;
    minFrac = std::min(minFrac, f);
    maxFrac = std::max(maxFrac, f);
    penumbra = penumbra || (f > 0.01 && f < 0.99);
    if (f == 0.0) {
      for (const auto& panel : p.sensors().sunSensor.current_A) darkSensors = darkSensors && panel[0] == 0.0;
    }
  }
  EXPECT_EQ(minFrac, 0.0);
  EXPECT_EQ(maxFrac, 1.0);
  EXPECT_TRUE(penumbra);
  EXPECT_TRUE(darkSensors);
}

TEST(PlantPlant, SensorFaults) {
  PlantConfig c = config(R"(
[models]
sensor_noise = false
[initial]
omega_BI_B_dps = [1.0, 1.0, 1.0]
[[faults.sensor]]
sensor = "magnetometer"
kind = "off"
start_s = 0.5
end_s = 1.0
[[faults.sensor]]
sensor = "gyroscope"
kind = "stuck"
start_s = 0.45
end_s = 1.0
[[faults.sensor]]
sensor = "temperature"
kind = "offset"
value = 1.0
[[faults.sensor]]
sensor = "gnss"
kind = "intermittent"
probability = 0.5
[[faults.sensor]]
sensor = "sun"
kind = "off"
panel = "+X"
)");
  Plant p = make(c);
  MtqCommand off;
  std::array<std::int16_t, 3> held{};
  int gnssMissing = 0;
  for (int k = 1; k <= 200; ++k) {
    p.advance(off);
    const double t = 0.1 * k;
    const auto& s = p.sensors();
    EXPECT_EQ(s.magnetometer.valid, !(t >= 0.5 - 1e-9 && t < 1.0 - 1e-9)) << t;
    if (k == 4) held = s.gyroscope.raw;
    if (k >= 5 && k <= 9) {
      EXPECT_EQ(s.gyroscope.raw, held) << t;
    }
    EXPECT_NEAR(s.temperature.temperature_K - p.truth().temperature_K, 1.0, 0.002);
    gnssMissing += s.gnss.valid ? 0 : 1;
    EXPECT_FALSE(s.sunSensor.valid[0][0]);
    EXPECT_TRUE(s.sunSensor.valid[1][0]);
  }
  EXPECT_NE(p.sensors().gyroscope.raw, held);  // released after 1 s
  EXPECT_NEAR(gnssMissing, 100, 25);
}

TEST(PlantPlant, ActuatorFaultsAndEnableBits) {
  PlantConfig c = config(R"(
[[faults.actuator]]
coil = "rod-x"
kind = "open"
[[faults.actuator]]
coil = "aircoil-z"
kind = "stuck"
start_s = 0.2
)");
  Plant p = make(c);
  MtqCommand cmd;
  cmd.duty = {0.5, 0.5, 0.1};
  cmd.enableMask = 0x7;
  p.advance(cmd);
  EXPECT_EQ(p.truth().dipole_B_Am2.x(), 0.0);  // open coil
  EXPECT_GT(p.truth().dipole_B_Am2.y(), 0.0);
  p.advance(cmd);                // 0.1 .. 0.2 s, duty 0.1 on z
  const double zHeld = p.truth().dipole_B_Am2.z();
  EXPECT_NEAR(zHeld, 0.1 * 3.3 / 12.9 * 325 * 8.5e-3, 1e-12);
  cmd.duty = {0.5, -0.5, -0.9};  // stuck from 0.2 s at the duty applied before: 0.1
  p.advance(cmd);
  EXPECT_DOUBLE_EQ(p.truth().dipole_B_Am2.z(), zHeld);
  EXPECT_LT(p.truth().dipole_B_Am2.y(), 0.0);
  cmd.enableMask = 0x1;          // y and z channels disabled
  p.advance(cmd);
  EXPECT_EQ(p.truth().dipole_B_Am2.y(), 0.0);
  cmd.duty = {std::nan(""), 2.0, 0.0};
  cmd.enableMask = 0x7;
  p.advance(cmd);
  EXPECT_EQ(p.counters().nonFiniteCommand, 1U);
  EXPECT_EQ(p.counters().dutyClipped, 1U);
  EXPECT_TRUE(p.truth().omega_BI_B_radps.allFinite());
}

TEST(PlantPlant, GyroRangeSelection) {
  Plant p = make(config("[initial]\nomega_BI_B_dps = [150.0, 0.0, 0.0]\n[models]\nsensor_noise = false\n"));
  p.advance(MtqCommand{});
  EXPECT_TRUE(p.sensors().gyroscope.saturated[0]);
  p.setGyroRange(GyroRange::Dps250);
  p.advance(MtqCommand{});
  EXPECT_FALSE(p.sensors().gyroscope.saturated[0]);
  EXPECT_EQ(p.sensors().gyroscope.range, GyroRange::Dps250);
  EXPECT_NEAR(p.sensors().gyroscope.raw[0] / 131.2, p.truth().omega_BI_B_radps.x() / kDeg, 0.05);
}

TEST(PlantPlant, CreateRejectsBadConfig) {
  PlantConfig c = config("");
  c.spacecraft.mass.mass_kg = -1.0;
  auto p = Plant::create(c);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().key, "mass.mass_kg");
}

}  // namespace
}  // namespace adcs::plant
