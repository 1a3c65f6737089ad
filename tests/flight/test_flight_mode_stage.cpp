// Pipeline stage "mode management" (mode_stage.hpp): the mode manager's inputs from the cycle's
// stages (rate sources in order gyro, B-dot, saturated full scale; the bias of the cycle's start), and
// when the estimator runs.
#include <gtest/gtest.h>

#include "adcs/flight/mode_stage.hpp"

using namespace adcs::flight;

namespace {
SensedState healthy() {
  SensedState s;
  s.sensors.magUsable = true;
  s.sensors.gyroUsable = true;
  s.sensors.omega_B_radps = Vec3(0.011, 0.0, 0.0);
  s.bdotReady = true;
  s.omegaBdot_B_radps = Vec3(0.0, 0.02, 0.0);
  return s;
}
Environment orbit() {
  Environment e;
  e.eph.orbitValid = true;
  e.eph.fieldValid = true;
  return e;
}
}  // namespace

TEST(FlightModeStage, RateSourcesAndDiagnostics) {
  const FlightParameters p;
  CycleInputs in;
  in.gyro.range_radps = 2.18;
  EstimatorPrior prior;
  prior.ready = true;
  prior.gyroBias_B_radps = Vec3(0.001, 0.0, 0.0);
  SensedState s = healthy();
  ModeInputs mi = modeInputs(in, s, orbit(), prior, 0.1, p);
  EXPECT_DOUBLE_EQ(mi.dt_s, 0.1);
  EXPECT_TRUE(mi.estimatorReady);
  EXPECT_TRUE(mi.nominalDiagnosticsOk);
  EXPECT_TRUE(mi.detumbleDiagnosticsOk);
  EXPECT_NEAR(mi.rateMagnitude_radps, 0.010, 1e-15) << "the gyro minus the bias of the cycle's start";
  EXPECT_NEAR(mi.nominalRate_B_radps.x(), 0.010, 1e-15);
  EXPECT_EQ(mi.bdotRate_B_radps, s.omegaBdot_B_radps);
  s.sensors.gyroUsable = false;
  mi = modeInputs(in, s, orbit(), prior, 0.1, p);
  EXPECT_NEAR(mi.rateMagnitude_radps, 0.02, 1e-15) << "no gyro: the B-dot estimate";
  EXPECT_FALSE(mi.nominalDiagnosticsOk);
  EXPECT_FALSE(mi.nominalRateValid);
  s.bdotReady = false;
  s.sensors.gyroSaturated = true;
  mi = modeInputs(in, s, orbit(), prior, 0.1, p);
  EXPECT_DOUBLE_EQ(mi.rateMagnitude_radps, 2.18) << "saturated: at least the full scale";
  EXPECT_TRUE(mi.nominalRateValid);
  // The gyro detumbling law needs the gyro for its diagnostics.
  FlightParameters g;
  g.detumble.law = DetumbleLaw::GyroProjected;
  EXPECT_FALSE(modeInputs(in, s, orbit(), prior, 0.1, g).detumbleDiagnosticsOk);
  Environment noOrbit;
  EXPECT_FALSE(modeInputs(in, healthy(), noOrbit, prior, 0.1, p).nominalDiagnosticsOk);
}

TEST(FlightModeStage, EstimatesInStandbyAndNominalAndInDetumblingOnceTheRatesAreLow) {
  const FlightParameters p;
  CycleInputs in;
  in.battery.status = {true, false};
  ModeStage stage(Mode::Standby);
  ModeDecision d = stage.update(in, healthy(), orbit(), EstimatorPrior{}, 0.1, p);
  EXPECT_EQ(d.mode, Mode::Standby);
  EXPECT_TRUE(d.estimate);
  EXPECT_FALSE(d.changed);
  in.commands.modeRequest = ModeRequest::Detumbling;
  d = stage.update(in, healthy(), orbit(), EstimatorPrior{}, 0.1, p);
  EXPECT_EQ(d.mode, Mode::Detumbling);
  EXPECT_TRUE(d.changed);
  EXPECT_FALSE(d.estimate) << "entering Detumbling restarts the rate dwell";
  in.commands.modeRequest = ModeRequest::None;
  d = stage.update(in, healthy(), orbit(), EstimatorPrior{}, 0.1, p);
  EXPECT_TRUE(d.estimate) << "the B-dot rate (0.02 rad/s) is below the 0.035 rad/s trigger";
  SensedState fast = healthy();
  fast.omegaBdot_B_radps = Vec3(0.1, 0.0, 0.0);
  d = stage.update(in, fast, orbit(), EstimatorPrior{}, 0.1, p);
  EXPECT_EQ(d.mode, Mode::Detumbling);
  EXPECT_FALSE(d.estimate) << "tumbling: no estimation";
  EXPECT_EQ(stage.mode(), Mode::Detumbling);
}
