// Pipeline stage "attitude determination" (attitude_determination.hpp) on a synthetic still scene with
// noise-free vectors: Wahba collection to a running filter, the gyro-gap bridge, the aid-source status of
// each update (innovation z - h, its variance, test ratio = NIS / gate, fused or rejected), divergence
// back to Wahba, and the switch-off when the mode does not estimate.
#include <cmath>

#include <gtest/gtest.h>

#include "adcs/flight/attitude_determination.hpp"

using namespace adcs::flight;

namespace {

struct Scene {
  Quat q_BI = fromRotationVector(Vec3(0.3, -0.5, 0.8));
  Vec3 bias_B_radps = Vec3(2e-3, -1e-3, 5e-4);
  Vec3 field_I_T = Vec3(20e-6, -15e-6, 30e-6);
  Vec3 sun_I = Vec3(0.3, 0.9, -0.2).normalized();

  SensedState sensed(bool gyro = true) const {
    SensedState s;
    s.sensors.magUsable = true;
    s.sensors.magField_B_T = rotate(q_BI, field_I_T);
    s.sensors.gyroUsable = gyro;
    s.sensors.omega_B_radps = gyro ? bias_B_radps : Vec3::Zero();  // at rest: the gyro reads its bias
    s.sensors.sunUsable = true;
    s.sensors.sun.lit = true;
    s.sensors.sun.sun_B = rotate(q_BI, sun_I);
    s.sensors.sun.intensity = 1.0;  // full sun, every lit face inside its cut (sun_gate.hpp Wahba gate)
    return s;
  }
  Environment env() const {
    Environment e;
    e.eph.fieldValid = true;
    e.eph.magField_I_T = field_I_T;
    e.eph.sunValid = true;
    e.eph.sun_I = sun_I;
    e.sunVisible = true;
    e.sunForEstimator = true;
    return e;
  }
};

FlightParameters params() {
  FlightParameters p;
  p.estimator.albedoEnabled = false;  // the plain unit-vector sun update (no orbit in this scene anyway)
  return p;
}

CycleTime cycle(int k) {
  CycleTime t;
  t.t_s = 0.1 * k;
  t.dt_s = 0.1;
  return t;
}

// Cycles until the filter runs (or -1 within n cycles).
int cyclesToRun(AttitudeDetermination& a, const Scene& s, const FlightParameters& p, int n, int gapFrom = -1,
                int gapCycles = 0) {
  for (int k = 0; k < n; ++k) {
    const bool gyro = !(k >= gapFrom && k < gapFrom + gapCycles);
    if (a.update(true, s.sensed(gyro), s.env(), cycle(k), p).state == EstimatorState::Running) return k;
  }
  return -1;
}

}  // namespace

TEST(FlightAttitudeDetermination, WahbaCollectionStartsTheFilterAtTheTruth) {
  const Scene s;
  const FlightParameters p = params();
  AttitudeDetermination a;
  EXPECT_FALSE(a.prior().ready);
  const AttitudeEstimate first = a.update(true, s.sensed(), s.env(), cycle(0), p);
  EXPECT_EQ(first.state, EstimatorState::Collecting);
  EXPECT_FALSE(first.initialised);
  EXPECT_TRUE(first.notConverged);
  EXPECT_FALSE(first.magnetometer.tested) << "no update while collecting";
  // 5 solutions 2 s apart: running after ~8 s.
  const int k = cyclesToRun(a, s, p, 200);
  ASSERT_GT(k, 70);
  ASSERT_LT(k, 100);
  const EstimatorPrior prior = a.prior();
  ASSERT_TRUE(prior.ready);
  EXPECT_LT((prior.gyroBias_B_radps - s.bias_B_radps).norm(), 1e-6) << "eq. 20-23 on a still body: the gyro mean";
  const AttitudeEstimate e = a.update(true, s.sensed(), s.env(), cycle(k + 1), p);
  EXPECT_LT(rotationAngle(multiply(e.q_BI, conjugate(s.q_BI))), 1e-6);
  EXPECT_LT(e.omega_BI_B_radps.norm(), 1e-6);
}

TEST(FlightAttitudeDetermination, ShortGyroGapsAreBridgedLongOnesRestartTheCollection) {
  const Scene s;
  FlightParameters p = params();
  AttitudeDetermination base;
  const int nominal = cyclesToRun(base, s, p, 200);
  AttitudeDetermination bridged;
  EXPECT_EQ(cyclesToRun(bridged, s, p, 400, 30, 3), nominal) << "0.3 s < estimator.gyroGapBridge 0.35 s";
  AttitudeDetermination restarted;
  EXPECT_GT(cyclesToRun(restarted, s, p, 400, 30, 5), nominal + 30) << "0.5 s gap: the collection restarts";
  p.estimator.gyroGapBridge_s = 1.0;
  AttitudeDetermination longer;
  EXPECT_EQ(cyclesToRun(longer, s, p, 400, 30, 5), nominal) << "the bridge is the parameter";
}

TEST(FlightAttitudeDetermination, EachUpdatePublishesItsAidSourceStatus) {
  const Scene s;
  const FlightParameters p = params();
  AttitudeDetermination a;
  int k = cyclesToRun(a, s, p, 200);
  ASSERT_GE(k, 0);
  AttitudeEstimate e;
  for (int i = 0; i < 50; ++i) e = a.update(true, s.sensed(), s.env(), cycle(++k), p);
  for (const AidSourceStatus* st : {&e.magnetometer, &e.sun}) {
    EXPECT_TRUE(st->tested);
    EXPECT_TRUE(st->fused);
    EXPECT_FALSE(st->rejected);
    EXPECT_LT(st->testRatio, 1.0);
    EXPECT_LT(st->innovation_B.norm(), 1e-6) << "noise-free vectors at the truth";
  }
  const double sigmaMag2 = p.estimator.magSigma_rad * p.estimator.magSigma_rad;
  for (int i = 0; i < 3; ++i) EXPECT_GE(e.magnetometer.innovationVariance_B[i], sigmaMag2) << "S = H P H' + R >= R";
  // A magnetometer reading 30 deg off: the innovation is z - h at the estimate, far beyond the gate.
  SensedState bad = s.sensed();
  const Vec3 b_B_T = rotate(multiply(fromRotationVector(Vec3(0.0, 0.0, 0.5236)), s.q_BI), s.field_I_T);
  bad.sensors.magField_B_T = b_B_T;
  const Quat before = e.q_BI;
  const AttitudeEstimate r = a.update(true, bad, s.env(), cycle(++k), p);
  EXPECT_TRUE(r.magnetometer.tested);
  EXPECT_TRUE(r.magnetometer.rejected);
  EXPECT_FALSE(r.magnetometer.fused);
  EXPECT_GT(r.magnetometer.testRatio, 1.0);
  const Vec3 expected = b_B_T.normalized() - rotate(before, s.field_I_T.normalized());
  EXPECT_LT((r.magnetometer.innovation_B - expected).norm(), 1e-5);
  // The test ratio is the NIS over the gate: with S ~ diagonal here, sum y_i^2 / S_ii.
  double nis = 0.0;
  for (int i = 0; i < 3; ++i) nis += std::pow(r.magnetometer.innovation_B[i], 2) / r.magnetometer.innovationVariance_B[i];
  EXPECT_NEAR(r.magnetometer.testRatio, nis / p.estimator.gateChi2, 0.05 * nis / p.estimator.gateChi2);
  EXPECT_TRUE(r.sun.fused) << "the sun is still consistent";
}

TEST(FlightAttitudeDetermination, RepeatedRejectionsInflateThenResetToWahba) {
  const Scene s;
  FlightParameters p = params();
  p.estimator.divergenceRejectCount = 10;
  AttitudeDetermination a;
  int k = cyclesToRun(a, s, p, 200);
  ASSERT_GE(k, 0);
  Scene wrong = s;
  wrong.field_I_T = Vec3(-30e-6, 10e-6, 5e-6);  // the reference field disagrees with the measurement
  SensedState bad = s.sensed();
  bool inflated = false;
  int resetAt = -1;
  for (int i = 1; i <= 12 && resetAt < 0; ++i) {
    const AttitudeEstimate e = a.update(true, bad, wrong.env(), cycle(++k), p);
    inflated = inflated || e.inflated;
    if (e.reset) {
      resetAt = i;
      EXPECT_EQ(e.state, EstimatorState::Collecting);
      EXPECT_FALSE(e.initialised);
    }
  }
  EXPECT_TRUE(inflated) << "at half the reject count the attitude covariance is inflated";
  EXPECT_EQ(resetAt, 10);
  EXPECT_FALSE(a.prior().ready);
}

TEST(FlightAttitudeDetermination, OffWhenTheModeDoesNotEstimateAndTheRateIsHeldWithoutGyro) {
  const Scene s;
  const FlightParameters p = params();
  AttitudeDetermination a;
  int k = cyclesToRun(a, s, p, 200);
  ASSERT_GE(k, 0);
  SensedState spinning = s.sensed();
  spinning.sensors.omega_B_radps = s.bias_B_radps + Vec3(0.01, 0.0, 0.0);
  const AttitudeEstimate withGyro = a.update(true, spinning, s.env(), cycle(++k), p);
  const AttitudeEstimate noGyro = a.update(true, s.sensed(false), s.env(), cycle(++k), p);
  EXPECT_EQ(noGyro.omega_BI_B_radps, withGyro.omega_BI_B_radps) << "the last rate is held";
  const AttitudeEstimate off = a.update(false, s.sensed(), s.env(), cycle(++k), p);
  EXPECT_EQ(off.state, EstimatorState::Off);
  EXPECT_FALSE(off.initialised);
  EXPECT_FALSE(a.prior().ready);
  EXPECT_EQ(off.q_BI.w, 1.0);
}
