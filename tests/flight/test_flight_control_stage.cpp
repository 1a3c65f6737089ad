// Pipeline stage "control and allocation" (control_stage.hpp): the law of each mode (B-dot with eq. 86,
// the LQR's rate-damping fallback before its first table, eq. 86 alone without an estimate), the NaN
// discard, and the coil drive of the dipole that goes out.
#include <gtest/gtest.h>

#include "adcs/flight/control_stage.hpp"
#include "flight_truth_sim.hpp"

using namespace adcs::flight;

namespace {
struct Cycle {
  CycleTime time{};
  SensedState sensed{};
  Environment env{};
  EstimatorPrior prior{};
  AttitudeEstimate estimate{};
  PointingTarget pointing{};
  ControlInputs inputs(Mode mode) const { return {time, mode, false, sensed, env, prior, estimate, pointing}; }
};

Cycle cycleWithField() {
  Cycle c;
  c.time.dt_s = 0.1;
  c.sensed.sensors.magUsable = true;
  c.sensed.sensors.gyroUsable = true;
  c.sensed.sensors.magField_B_T = Vec3(20e-6, -10e-6, 30e-6);
  return c;
}
}  // namespace

TEST(FlightControlStage, BdotWithResidualCompensationInDetumbling) {
  const FlightParameters p;
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());
  ControlStage stage;
  Cycle c = cycleWithField();
  c.sensed.bdotReady = true;
  c.sensed.bdot_B_Tps = Vec3(1e-6, -2e-6, 0.5e-6);
  const ActuatorCommand cmd = stage.update(c.inputs(Mode::Detumbling), eph, p);
  const Vec3 expected = saturateDipole(Vec3(-1e4 * c.sensed.bdot_B_Tps - p.actuator.residualDipole_Am2), p.actuator).dipole_B_Am2;
  EXPECT_LT((cmd.dipole_B_Am2 - expected).norm(), 1e-15);
  EXPECT_EQ(cmd.torque_B_Nm, Vec3::Zero());
  EXPECT_EQ(cmd.residualDipoleEstimate_B_Am2, p.actuator.residualDipole_Am2) << "m_hat: no online estimate";
}

TEST(FlightControlStage, NominalWithoutAnEstimateAppliesEq86Alone) {
  const FlightParameters p;
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());
  ControlStage stage;
  const Cycle c = cycleWithField();  // estimate not initialised
  const ActuatorCommand cmd = stage.update(c.inputs(Mode::Nominal), eph, p);
  EXPECT_LT((cmd.dipole_B_Am2 + p.actuator.residualDipole_Am2).norm(), 1e-15);
  FlightParameters off = p;
  off.actuator.residualCompensation = false;
  EXPECT_EQ(stage.update(c.inputs(Mode::Nominal), eph, off).dipole_B_Am2, Vec3::Zero());
  EXPECT_EQ(stage.update(c.inputs(Mode::Standby), eph, p).dipole_B_Am2, Vec3::Zero()) << "Stand-by never actuates";
}

TEST(FlightControlStage, LqrFallsBackToRateDampingBeforeItsFirstTable) {
  FlightParameters p;
  p.actuator.residualCompensation = false;
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());  // no TLE, no prediction: no table ever
  ControlStage stage;
  Cycle c = cycleWithField();
  c.estimate.initialised = true;
  c.estimate.notConverged = false;  // past the pointing gate
  c.pointing.target.ok = true;
  c.pointing.omega_BT_B_radps = Vec3(0.002, -0.001, 0.0005);
  const ActuatorCommand cmd = stage.update(c.inputs(Mode::Nominal), eph, p);
  EXPECT_FALSE(cmd.pointingGated);
  EXPECT_TRUE(cmd.lqrFallback);
  EXPECT_FALSE(cmd.lqrRateLimited);
  const Vec3& b = c.sensed.sensors.magField_B_T;
  const Vec3 m = 1e-4 * c.pointing.omega_BT_B_radps.cross(b) / b.squaredNorm();  // m = k (omega_BT x b) / |b|^2
  EXPECT_LT((cmd.dipole_B_Am2 - saturateDipole(m, p.actuator).dipole_B_Am2).norm(), 1e-12);
  EXPECT_LT((cmd.torque_B_Nm - cmd.dipole_B_Am2.cross(b)).norm(), 1e-20);
  c.pointing.omega_BT_B_radps = Vec3(0.02, 0.0, 0.0);  // above control.lqrRateLimit 0.015 rad/s
  EXPECT_TRUE(stage.update(c.inputs(Mode::Nominal), eph, p).lqrRateLimited);
}

TEST(FlightControlStage, PointingGateHoldsTheLawBackExactlyUntilTheEstimatorConvergesThenLatches) {
  // Issue 14 item 3: the attitude law runs only with every attitude sigma within
  // estimator.convergedSigma (notConverged false) and every bias sigma within
  // control.pointingGateBiasSigma; until then rate damping at lqrRateLimitDamping with eq. 86.
  FlightParameters p;
  p.actuator.residualEstimator.enabled = false;  // eq. 86 with m_hat, so the hold dipole is known exactly
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());
  ControlStage stage;
  Cycle c = cycleWithField();
  c.estimate.initialised = true;
  c.pointing.target.ok = true;
  c.pointing.omega_BT_B_radps = Vec3(0.002, -0.001, 0.0005);
  const Vec3& b = c.sensed.sensors.magField_B_T;
  const Vec3 hold = saturateDipole(Vec3(p.control.lqrRateLimitDamping_Nms * c.pointing.omega_BT_B_radps.cross(b) /
                                            b.squaredNorm() - p.actuator.residualDipole_Am2),
                                   p.actuator, SaturationMethod::DirectionPreserving).dipole_B_Am2;
  const double gate = p.control.pointingGateBiasSigma_radps;
  struct Case { bool notConverged; double biasSigma; bool gated; };
  for (const Case k : {Case{true, 0.0, true}, Case{false, 1.0001 * gate, true}, Case{false, 0.9999 * gate, false},
                       Case{false, gate, false}, Case{true, 0.5 * gate, true}}) {
    c.estimate.notConverged = k.notConverged;
    c.estimate.thermal.biasSigmaMax_radps = k.biasSigma;
    ControlStage fresh;  // the gate latches (below): each case from a new estimate
    const ActuatorCommand cmd = fresh.update(c.inputs(Mode::Nominal), eph, p);
    EXPECT_EQ(cmd.pointingGated, k.gated) << k.notConverged << " " << k.biasSigma;
    EXPECT_EQ(pointingGateOpen(c.estimate, p), !k.gated);
    if (k.gated) {
      EXPECT_LT((cmd.dipole_B_Am2 - hold).norm(), 1e-12);
    } else {
      EXPECT_TRUE(cmd.lqrFallback) << "the law's own path (no table yet here)";
    }
  }
  // Latched: once open it stays open while the estimate runs (a sigma about b growing past the bound
  // in an eclipse does not close it); a lost or reset estimate closes it until it converges again.
  c.estimate.notConverged = false;
  c.estimate.thermal.biasSigmaMax_radps = 0.5 * gate;
  EXPECT_FALSE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated);
  c.estimate.notConverged = true;
  c.estimate.thermal.biasSigmaMax_radps = 10.0 * gate;
  EXPECT_FALSE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated) << "latched open";
  c.estimate.reset = true;
  EXPECT_TRUE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated) << "a reset closes it";
  c.estimate.reset = false;
  EXPECT_TRUE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated) << "until converged again";
  c.estimate.notConverged = false;
  c.estimate.thermal.biasSigmaMax_radps = 0.5 * gate;
  EXPECT_FALSE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated);
  c.estimate.initialised = false;
  EXPECT_FALSE(pointingGateOpen(c.estimate, p));
  stage.update(c.inputs(Mode::Nominal), eph, p);  // a lost estimate (eq. 86 alone) closes it too
  c.estimate.initialised = true;
  c.estimate.notConverged = true;
  EXPECT_TRUE(stage.update(c.inputs(Mode::Nominal), eph, p).pointingGated);
  FlightParameters noBias = p;
  noBias.control.pointingGateBiasSigma_radps = 0.0;  // the bias condition off
  c.estimate.initialised = true;
  c.estimate.notConverged = false;
  c.estimate.thermal.biasSigmaMax_radps = 1.0;
  EXPECT_TRUE(pointingGateOpen(c.estimate, noBias));
}

TEST(FlightControlStage, DiscardAndTheCoilDrive) {
  ActuatorCommand cmd;
  cmd.dipole_B_Am2 = Vec3(0.1, -0.2, 0.05);
  cmd.torque_B_Nm = Vec3(1e-6, 0.0, 0.0);
  cmd.saturated = true;
  cmd.discard();
  EXPECT_EQ(cmd.dipole_B_Am2, Vec3::Zero());
  EXPECT_EQ(cmd.torque_B_Nm, Vec3::Zero());
  EXPECT_FALSE(cmd.saturated);
  const ActuatorParameters a;
  ControlStage stage;
  ProcessedSensors s;
  s.magUsable = true;
  s.magField_B_T = Vec3(20e-6, -10e-6, 30e-6);
  const Vec3 m(0.1, -0.2, 0.05);
  const CoilDrive d = stage.actuate(m, s, a);
  const PwmCommand pwm = pwmFromDipole(m, a);
  EXPECT_EQ(d.pwm.dutyPermille, pwm.dutyPermille);
  EXPECT_EQ(d.actuationWindow_ns, 80'000'000) << "0.8 of the 0.1 s period";
  EXPECT_LT((d.torqueExpected_B_Nm - m.cross(s.magField_B_T)).norm(), 1e-20) << "eq. 33";
  s.magUsable = false;
  EXPECT_EQ(stage.actuate(m, s, a).torqueExpected_B_Nm, Vec3::Zero());
}

TEST(FlightControlStage, TheLqrRateGoesThroughTheRateFilterWhenItIsOn) {
  // control.lqrRateFilterTime (rate_filter.hpp): the LQR path (here its rate damping before a table,
  // m = k (omega x b) / |b|^2, linear in the rate it is given) sees the filtered rate. A step in the
  // measured rate moves it by a = dt / (tau + dt) per cycle (no dipole in the coils, so no feed-forward);
  // an MEKF reset restarts the filter on the measurement; off, the step passes at once.
  FlightParameters p;
  p.actuator.residualCompensation = false;
  p.actuator.residualEstimator.enabled = false;
  p.control.lqrRateFilterTime_s = 2.0;
  const OnboardEphemeris eph(adcs::astro::IgrfModel::builtin());
  ControlStage stage;
  Cycle c = cycleWithField();
  c.estimate.initialised = true;
  c.estimate.notConverged = false;
  c.pointing.target.ok = true;
  c.sensed.sensors.magField_B_T = Vec3(0.0, 0.0, 30e-6);
  const Vec3& b = c.sensed.sensors.magField_B_T;
  auto dampingDipole = [&](const Vec3& w) { return Vec3(1e-4 * w.cross(b) / b.squaredNorm()); };
  c.pointing.omega_BT_B_radps = Vec3(1e-3, 0.0, 0.0);
  ActuatorCommand cmd = stage.update(c.inputs(Mode::Nominal), eph, p);
  EXPECT_LT((cmd.dipole_B_Am2 - dampingDipole(Vec3(1e-3, 0.0, 0.0))).norm(), 1e-12) << "starts on the measurement";
  stage.actuate(Vec3::Zero(), c.sensed.sensors, p.actuator);  // nothing in the coils: no feed-forward
  c.pointing.omega_BT_B_radps = Vec3(2e-3, 0.0, 0.0);
  cmd = stage.update(c.inputs(Mode::Nominal), eph, p);
  const double a = 0.1 / 2.1;
  EXPECT_LT((cmd.dipole_B_Am2 - dampingDipole(Vec3(1e-3 + a * 1e-3, 0.0, 0.0))).norm(), 1e-12);
  // An MEKF reset: the filter restarts on the measurement.
  stage.actuate(Vec3::Zero(), c.sensed.sensors, p.actuator);
  c.estimate.reset = true;
  cmd = stage.update(c.inputs(Mode::Nominal), eph, p);
  EXPECT_LT((cmd.dipole_B_Am2 - dampingDipole(Vec3(2e-3, 0.0, 0.0))).norm(), 1e-12);
  // Off: the measured rate itself.
  c.estimate.reset = false;
  FlightParameters off = p;
  off.control.lqrRateFilterTime_s = 0.0;
  ControlStage raw;
  c.pointing.omega_BT_B_radps = Vec3(1e-3, 0.0, 0.0);
  raw.update(c.inputs(Mode::Nominal), eph, off);
  c.pointing.omega_BT_B_radps = Vec3(2e-3, 0.0, 0.0);
  EXPECT_LT((raw.update(c.inputs(Mode::Nominal), eph, off).dipole_B_Am2 - dampingDipole(Vec3(2e-3, 0.0, 0.0))).norm(), 1e-12);
}
