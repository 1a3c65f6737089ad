// FlightCore API: construction, TLE upload (old TLE kept on error), modes through step(), outputs
// in Safe/Stand-by, NaN handling, time jumps, PWM/telemetry consistency.
#include <gtest/gtest.h>

#include "adcs/flight/allocation.hpp"
#include "adcs/flight/flight_core.hpp"
#include "flight_truth_sim.hpp"

using namespace adcs::flight;
using namespace adcs::flight::testsim;

TEST(FlightCore, TleUploadKeepsOldOnError) {
  auto core = FlightCore::create(FlightParameters{});
  ASSERT_TRUE(core.has_value());
  EXPECT_FALSE(core->hasTle());
  const auto [l1, l2] = jnanamTle();
  ASSERT_TRUE(core->uploadTle(l1, l2).has_value());
  EXPECT_TRUE(core->hasTle());
  std::string bad = l2;
  bad[68] = bad[68] == '0' ? '1' : '0';  // checksum
  const auto r = core->uploadTle(l1, bad);
  ASSERT_FALSE(r.has_value());
  EXPECT_FALSE(r.error().field.empty());
  EXPECT_TRUE(core->hasTle());
  // The old TLE still propagates: with no GNSS the orbit comes from SGP4.
  TruthSim sim(SimOptions{});
  CycleInputs in = sim.sense(0.0, 0);
  in.gnss.status.valid = false;
  const CycleOutputs& out = core->step(in);
  EXPECT_TRUE(out.sensorValidity & kSensorOrbit);
  EXPECT_GT(out.r_I_m.norm(), 6.5e6);
  EXPECT_LT((out.r_I_m - sim.r_I_m()).norm(), 1.0);  // same SGP4 as the truth
}

TEST(FlightCore, StandbySensesButDoesNotActuate) {
  auto core = FlightCore::create(FlightParameters{});
  TruthSim sim(SimOptions{});
  const auto& out = core->step(sim.sense(0.0, 0));
  EXPECT_EQ(out.mode, Mode::Standby);
  EXPECT_EQ(out.enableMask, 0);
  EXPECT_TRUE(out.sensorValidity & kSensorMag);
  EXPECT_TRUE(out.magFieldRef_I_T.norm() > 1e-5);  // ephemeris runs in Stand-by
  EXPECT_EQ(out.actuationWindow_ns, 80'000'000);  // 0.8 of 100 ms
}

TEST(FlightCore, LowBatteryGoesSafeAndStopsEverything) {
  auto core = FlightCore::create(FlightParameters{});
  SimOptions o;
  o.omega0_B_radps = Vec3(0.3, 0.2, 0.1);
  TruthSim sim(o);
  CycleInputs in = sim.sense(0.0, 0);
  in.commands.modeRequest = ModeRequest::Detumbling;
  core->step(in);
  in = sim.sense(0.1, 100'000'000);
  EXPECT_EQ(core->step(in).mode, Mode::Detumbling);
  in = sim.sense(0.2, 200'000'000);
  in.battery.stateOfCharge = 0.05;
  const auto& out = core->step(in);
  EXPECT_EQ(out.mode, Mode::Safe);
  EXPECT_TRUE(out.modeChanged);
  EXPECT_EQ(out.enableMask, 0);
  EXPECT_EQ(out.dipoleCommand_B_Am2.norm(), 0.0);
  EXPECT_EQ(out.estimatorState, EstimatorState::Off);
}

TEST(FlightCore, DetumblingCommandsOpposeBdotAndPwmMatchesDipole) {
  auto core = FlightCore::create(FlightParameters{});
  SimOptions o;
  o.omega0_B_radps = Vec3(0.3, -0.3, 0.3);
  TruthSim sim(o);
  for (int k = 0; k < 20; ++k) {
    CycleInputs in = sim.sense(k * 0.1, k * 100'000'000LL);
    if (k == 1) in.commands.modeRequest = ModeRequest::Detumbling;
    const auto& out = core->step(in);
    if (k > 3) {
      ASSERT_EQ(out.mode, Mode::Detumbling);
      // Dissipative: m . bdot < 0 (eq. 31), and duty = m / m_max.
      EXPECT_LT(out.dipoleCommand_B_Am2.dot(out.bdot_B_Tps), 0.0);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(out.dutyFraction[static_cast<std::size_t>(i)],
                    out.dipoleCommand_B_Am2[i] / fullDutyDipole(core->parameters().actuator)[i], 1e-12);
      }
      EXPECT_LT(out.omegaBdot_B_radps.norm(), 1.0);
    }
    sim.advance(k * 0.1, 0.1, Vec3::Zero());
  }
}

TEST(FlightCore, NanInputIsCountedAndNeverReachesTheOutputs) {
  auto core = FlightCore::create(FlightParameters{});
  TruthSim sim(SimOptions{});
  CycleInputs in = sim.sense(0.0, 0);
  in.gyro.omega_S_radps[0].y() = std::nan("");
  in.magnetometer.magField_S_T[0].z() = std::numeric_limits<double>::infinity();
  const auto& out = core->step(in);
  EXPECT_GE(out.faults.nanDetected, 1u);
  EXPECT_TRUE(out.diagnostics & kDiagNanDetected);
  EXPECT_TRUE(out.dipoleCommand_B_Am2.allFinite());
  EXPECT_TRUE(isFinite(out.q_BI));
  EXPECT_FALSE(out.sensorValidity & kSensorMag);
}

TEST(FlightCore, TimeJumpIsCountedAndRestartsDifferences) {
  auto core = FlightCore::create(FlightParameters{});
  TruthSim sim(SimOptions{});
  core->step(sim.sense(0.0, 0));
  core->step(sim.sense(0.1, 100'000'000));
  EXPECT_EQ(core->outputs().faults.timeJumps, 0u);
  CycleInputs in = sim.sense(0.2, 50'000'000'000LL);  // +50 s
  const auto& out = core->step(in);
  EXPECT_EQ(out.faults.timeJumps, 1u);
  EXPECT_TRUE(out.diagnostics & kDiagTimeJump);
  in = sim.sense(0.3, 50'100'000'000LL);
  in.commands.timeSet = true;
  EXPECT_EQ(core->step(in).faults.timeJumps, 2u);
}

TEST(FlightCore, EstimatorConvergesInStandbyAndResetWorks) {
  auto core = FlightCore::create(FlightParameters{});
  SimOptions o;
  o.omega0_B_radps = Vec3(0.01, -0.01, 0.005);
  o.q0_BI = fromRotationVector(Vec3(1.0, -0.5, 2.0));
  TruthSim sim(o);
  ASSERT_TRUE(core->uploadTle(sim.line1, sim.line2).has_value());
  // 150 s: the FOV-edge sun gates (sun_gate.hpp) hold back Wahba samples and sun updates near a face's
  // edge, so sigma reaches 0.01 rad later than the 120 s this test gave before them (0.0102 at 120 s).
  for (int k = 0; k < 1500; ++k) {
    core->step(sim.sense(k * 0.1, k * 100'000'000LL));
    sim.advance(k * 0.1, 0.1, Vec3::Zero());
  }
  const auto& out = core->outputs();
  EXPECT_EQ(out.estimatorState, EstimatorState::Running);
  EXPECT_LT(rotationAngle(multiply(sim.q_BI(), conjugate(out.q_BI))), 0.5 * M_PI / 180.0);
  EXPECT_LT((out.gyroBias_B_radps - sim.gyroBias()).norm(), 2e-3);
  EXPECT_LT(out.attitudeSigma_rad.maxCoeff(), 0.01);
  core->reset();
  EXPECT_EQ(core->outputs().estimatorState, EstimatorState::Off);
  EXPECT_EQ(core->outputs().faults.cycles, 0u);
  EXPECT_TRUE(core->hasTle());
}
