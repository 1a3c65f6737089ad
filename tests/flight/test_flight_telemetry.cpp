// Pipeline stage "telemetry" (telemetry.hpp): CycleOutputs from the stages' results, the counters it
// owns (one count per event, NaN in inputs and outputs counted apart), diagnostics of this cycle only,
// and the aid-source summaries.
#include <gtest/gtest.h>

#include "adcs/flight/telemetry.hpp"

using namespace adcs::flight;

namespace {
struct Results {
  CycleInputs in{};
  CycleTime time{};
  SensedState sensed{};
  Environment env{};
  ModeDecision mode{};
  AttitudeEstimate estimate{};
  PointingTarget pointing{};
  ActuatorCommand command{};
  CoilDrive drive{};
  bool nonFinite{false};
  CycleResults view() const { return {in, time, sensed, env, mode, estimate, pointing, command, drive, nonFinite}; }
};
AidSourceStatus tested(double ratio, bool rejected) {
  AidSourceStatus a;
  a.tested = true;
  a.rejected = rejected;
  a.fused = !rejected;
  a.testRatio = ratio;
  return a;
}
}  // namespace

TEST(FlightTelemetry, CountersAndDiagnosticsFromTheStagesResults) {
  const FlightParameters p;
  Telemetry t;
  Results r;
  r.sensed.sensors.nanInInputs = true;
  r.nonFinite = true;
  r.time.jumped = true;
  r.estimate.magnetometer = tested(3.0, true);
  r.estimate.reset = true;
  r.command.lqrFallback = true;
  r.command.lqr.sweepsCompleted = 7;
  const CycleOutputs& o = t.publish(r.view(), p);
  EXPECT_EQ(o.faults.cycles, 1u);
  EXPECT_EQ(o.faults.nanDetected, 2u) << "inputs and outputs counted apart, as before the pipeline";
  EXPECT_EQ(o.faults.timeJumps, 1u);
  EXPECT_EQ(o.faults.magGated, 1u);
  EXPECT_EQ(o.faults.sunGated, 0u);
  EXPECT_EQ(o.faults.estimatorResets, 1u);
  EXPECT_EQ(o.faults.lqrFallbackCycles, 1u);
  EXPECT_EQ(o.faults.lqrSweeps, 7u) << "copied from the LQR's own counter";
  EXPECT_EQ(o.faults.magUnusable, 1u);
  for (const std::uint32_t bit : {kDiagNanDetected, kDiagTimeJump, kDiagMagGated, kDiagEstimatorReset,
                                  kDiagMagUnusable, kDiagNoOrbit}) {
    EXPECT_NE(o.diagnostics & bit, 0u) << bit;
  }
  EXPECT_EQ(o.diagnostics & kDiagSunGated, 0u);
  // The next, clean cycle: counters stay, diagnostics are this cycle's only.
  Results clean;
  clean.sensed.sensors.magUsable = true;
  clean.sensed.sensors.gyroUsable = true;
  clean.env.eph.orbitValid = true;
  clean.estimate.notConverged = false;
  const CycleOutputs& o2 = t.publish(clean.view(), p);
  EXPECT_EQ(o2.faults.cycles, 2u);
  EXPECT_EQ(o2.faults.nanDetected, 2u);
  EXPECT_EQ(o2.diagnostics, 0u);
  t.reset();
  EXPECT_EQ(t.outputs().faults.cycles, 0u);
}

TEST(FlightTelemetry, AidSourceStatusAndSummaries) {
  const FlightParameters p;
  Telemetry t;
  Results r;
  r.estimate.magnetometer = tested(0.5, false);
  r.estimate.magnetometer.innovation_B = Vec3(1e-3, 0.0, -2e-3);
  t.publish(r.view(), p);
  r.estimate.magnetometer = tested(4.0, true);
  r.estimate.sun = tested(0.25, false);
  const CycleOutputs& o = t.publish(r.view(), p);
  EXPECT_EQ(o.magAid.testRatio, 4.0) << "this cycle's status";
  EXPECT_TRUE(o.magAid.rejected);
  EXPECT_EQ(o.magAidSummary.tested, 2u);
  EXPECT_EQ(o.magAidSummary.rejected, 1u);
  EXPECT_DOUBLE_EQ(o.magAidSummary.testRatioSum, 4.5);
  EXPECT_DOUBLE_EQ(o.magAidSummary.testRatioMax, 4.0);
  EXPECT_EQ(o.sunAidSummary.tested, 1u);
  EXPECT_EQ(o.sunAidSummary.rejected, 0u);
  AidSourceSummary s;
  accumulate(s, AidSourceStatus{});
  EXPECT_EQ(s.tested, 0u) << "an untested source adds nothing";
}

// The residual-dipole estimate and its status, from the control stage to CycleOutputs (what adcs-fsw
// puts on the bus as 0x3D0 and in fsw.json): off -> m_hat, not active, no sigma; on -> the filter's
// estimate, started from m_hat with its initial sigma (actuator.residualInitSigma) on every axis.
TEST(FlightTelemetry, ResidualDipoleEstimateAndStatusReachTheOutputs) {
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());
  Results r;
  r.time.dt_s = 0.1;
  r.sensed.sensors.magUsable = true;
  r.sensed.sensors.gyroUsable = true;
  r.sensed.sensors.magField_B_T = Vec3(20e-6, -10e-6, 30e-6);
  const auto cycle = [&](ControlStage& stage, const FlightParameters& p) {
    r.command = stage.update({r.time, Mode::Nominal, false, r.sensed, r.env, EstimatorPrior{}, r.estimate, r.pointing}, eph, p);  // the filter runs in Nominal only
    Telemetry t;
    return t.publish(r.view(), p);
  };
  FlightParameters p;
  ASSERT_TRUE(p.actuator.residualEstimator.enabled) << "on by default (docs/results.md \"Issue 14\")";
  p.actuator.residualEstimator.enabled = false;
  ControlStage off;
  const CycleOutputs o = cycle(off, p);
  EXPECT_FALSE(o.residualEstimationEnabled);
  EXPECT_FALSE(o.residualEstimateActive);
  EXPECT_EQ(o.residualDipoleEstimate_B_Am2, p.actuator.residualDipole_Am2);
  EXPECT_EQ(o.residualDipoleSigma_B_Am2, Vec3::Zero());
  EXPECT_EQ(o.residualRejected, 0u);

  p.actuator.residualEstimator.enabled = true;
  p.actuator.residualEstimator.initSigma_Am2 = 0.015;
  ControlStage on;
  const CycleOutputs o1 = cycle(on, p);
  EXPECT_TRUE(o1.residualEstimationEnabled);
  EXPECT_TRUE(o1.residualEstimateActive);
  EXPECT_EQ(o1.residualDipoleEstimate_B_Am2, p.actuator.residualDipole_Am2) << "the filter starts from m_hat";
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(o1.residualDipoleSigma_B_Am2[i], 0.015, 1e-12) << i;
  // A gyro step far beyond 5 sigma is an outlier: counted, and the count reaches the outputs.
  r.sensed.sensors.omega_B_radps = Vec3(0.5, 0.0, 0.0);
  const CycleOutputs o2 = cycle(on, p);
  EXPECT_EQ(o2.residualRejected, 1u);
  EXPECT_TRUE(o2.residualEstimateActive);
}
