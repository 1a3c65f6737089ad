// Magnetic LQR (magnetic_lqr.hpp): the background sweep's timing, the look-ahead ephemeris, the sign
// of the law, and a closed loop on a rigid body whose field is the on-board model itself, with the
// eq. 63 residual-dipole disturbance (Gauss-Markov, as the plant, docs/plant.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>
#include <cstdlib>

#include <Eigen/Eigenvalues>

#include "adcs/astro/igrf.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/tle.hpp"
#include "adcs/flight/allocation.hpp"
#include "adcs/flight/control.hpp"
#include "adcs/flight/guidance.hpp"
#include "adcs/flight/magnetic_lqr.hpp"
#include "adcs/flight/parameter_table.hpp"
#include "adcs/flight/rate_filter.hpp"

namespace adcs::flight {
namespace {

// The JNANAM SSO TLE of config/spacecraft/jnanam.toml (epoch 2023-07-02 00:00 UTC).
constexpr const char* kLine1 = "1 69696U 16025E   23183.00000000  .00002000  00000-0  49111-4 0  6963";
constexpr const char* kLine2 = "2 69696  97.3759 191.5890 0001000   0.0000   0.0000 15.24261762696964";
constexpr double kPeriod_s = 0.1;

struct Rig {
  Rig() : eph(astro::IgrfModel::builtin()) {
    const auto tle = astro::parseTle(kLine1, kLine2);
    EXPECT_TRUE(tle.has_value());
    eph.setPropagator(*astro::Sgp4::create(*tle));
    day = tle->epochUtc.day;
    frac0 = tle->epochUtc.fraction;
  }
  const EphemerisState& at(double t_s) { return eph.update(day, frac0 + t_s / 86400.0, false, Vec3::Zero(), Vec3::Zero(), ep); }
  double timeline(double t_s) const { return timelineSeconds(day, frac0 + t_s / 86400.0); }
  OnboardEphemeris eph;
  EphemerisParameters ep{};
  double day{0.0};
  double frac0{0.0};
};

// One control cycle of the closed-loop tests: the error of q_BI against the target q_TO relative to the
// orbit frame `of`, the sweep's background work, and the saturated LQR dipole (zero until a table).
struct LqrCycle {
  Quat q_TB;
  Vec3 m_B_Am2;
};
LqrCycle lqrCycle(MagneticLqr& lqr, const Rig& rig, double t, const OrbitFrameState& of, const Quat& q_TO,
                  const Quat& q_BI, const Vec3& w_B, const ControlParameters& p, const ActuatorParameters& a,
                  const Vec3& limits_Am2) {
  LqrCycle c{errorQuaternion(q_BI, multiply(q_TO, of.q_OI)), Vec3::Zero()};
  const Vec3 w_BT_B = w_B - rotate(q_BI, of.omega_OI_I_radps);
  lqr.advance(rig.day, rig.frac0 + t / 86400.0, kPeriod_s, rig.eph, q_TO, p, limits_Am2);
  if (lqr.ready(rig.timeline(t))) c.m_B_Am2 = saturateDipole(lqr.dipole_B_Am2(rig.timeline(t), c.q_TB, w_BT_B), a).dipole_B_Am2;
  return c;
}

TEST(FlightMagneticLqr, PredictionEqualsTheCycleEphemerisAtTheSameTime) {
  Rig rig;
  EXPECT_FALSE(rig.eph.predict(rig.day, rig.frac0).has_value());  // no coefficients before a full evaluation
  rig.at(0.0);
  for (double t : {0.0, 1000.0, 5000.0}) {
    OnboardEphemeris fresh(astro::IgrfModel::builtin());
    fresh.setPropagator(*astro::Sgp4::create(*astro::parseTle(kLine1, kLine2)));
    const EphemerisState& s = fresh.update(rig.day, rig.frac0 + t / 86400.0, false, Vec3::Zero(), Vec3::Zero(), rig.ep);
    const auto p = rig.eph.predict(rig.day, rig.frac0 + t / 86400.0);
    ASSERT_TRUE(p.has_value());
    EXPECT_LT((p->r_I_m - s.r_I_m).norm(), 1e-6);
    EXPECT_LT((p->magField_I_T - s.magField_I_T).norm(), 1e-6 * s.magField_I_T.norm());
  }
}

TEST(FlightMagneticLqr, FirstTableIsReadyAtItsStartAndTablesKeepComing) {
  Rig rig;
  ControlParameters p;
  MagneticLqr lqr;
  const int steps = static_cast<int>(std::ceil(p.lqrHorizon_s / p.lqrGridStep_s));
  const double lead_s = std::ceil(static_cast<double>(steps) / p.lqrStepsPerCycle) * kPeriod_s + p.lqrGridStep_s;
  double firstReady = -1.0;
  for (int k = 0; k < 6000; ++k) {  // 600 s
    const double t = k * kPeriod_s;
    rig.at(t);
    lqr.advance(rig.day, rig.frac0 + t / 86400.0, kPeriod_s, rig.eph, Quat::identity(), p);
    if (lqr.ready(rig.timeline(t))) {
      if (firstReady < 0.0) firstReady = t;
    } else if (firstReady >= 0.0) {
      ADD_FAILURE() << "gap in the gain tables at t = " << t;
      break;
    }
  }
  EXPECT_NEAR(firstReady, lead_s, kPeriod_s + 1e-9);
  // A cycle time a rounding error before the active table's start still has a gain (the flight core's
  // cycle time and the sweep's start are rounded differently; pegasus-tipoff lost one cycle per ~37
  // sweeps to that), and the gain there is the table's first one.
  const LqrGainTable& table = lqr.activeTable();
  ASSERT_TRUE(table.valid);
  EXPECT_TRUE(lqr.ready(table.t0_s - 1e-7));
  EXPECT_EQ((lqr.gain(table.t0_s - 1e-7) - table.gains[0]).norm(), 0.0);
  EXPECT_FALSE(lqr.ready(table.t0_s - 0.01));
  // 600 s with one table every lead_s.
  EXPECT_GE(lqr.counters().sweepsCompleted, static_cast<std::uint32_t>(600.0 / lead_s) - 1);
  EXPECT_EQ(lqr.counters().predictionFailures, 0U);
  lqr.reset();
  EXPECT_FALSE(lqr.ready(rig.timeline(600.0)));
}

TEST(FlightMagneticLqr, NoPropagatorMeansNoTableAndCountedFailures) {
  OnboardEphemeris eph(astro::IgrfModel::builtin());
  MagneticLqr lqr;
  ControlParameters p;
  for (int k = 0; k < 100; ++k) lqr.advance(2460127.5, k * kPeriod_s / 86400.0, kPeriod_s, eph, Quat::identity(), p);
  EXPECT_FALSE(lqr.ready(timelineSeconds(2460127.5, 0.0) + 100.0));
  EXPECT_EQ(lqr.counters().predictionFailures, 100U);
  EXPECT_EQ(lqr.counters().sweepsCompleted, 0U);
}

// The law restores: over a table, a small attitude error with no rate gets a torque whose mean
// component along the error is negative (the field turns, so single instants may not), and the
// rate part damps the same way. Sign conventions as eq. 35 (q_TB, omega_BT_B_radps).
TEST(FlightMagneticLqr, TorqueOpposesErrorAndRateOnAverage) {
  Rig rig;
  ControlParameters p;
  MagneticLqr lqr;
  double t = 0.0;
  for (; !lqr.ready(rig.timeline(t)); t += kPeriod_s) {
    rig.at(t);
    lqr.advance(rig.day, rig.frac0 + t / 86400.0, kPeriod_s, rig.eph, Quat::identity(), p);
    ASSERT_LT(t, 200.0);
  }
  double alongError = 0.0, alongRate = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 e = Vec3::Zero();
    e[axis] = 1.0;
    const Quat q_TB = fromRotationVector(0.02 * e);
    const EphemerisState& s = rig.at(t);
    const OrbitFrameState of = jnanamOrbitFrame(s.r_I_m, s.v_I_mps);
    const Vec3 b_B_T = rotate(conjugate(q_TB), rotate(of.q_OI, s.magField_I_T));
    const Vec3 mTheta = lqr.dipole_B_Am2(rig.timeline(t), q_TB, Vec3::Zero());
    alongError += mTheta.cross(b_B_T).dot(rotate(conjugate(q_TB), e));
    const Vec3 mRate = lqr.dipole_B_Am2(rig.timeline(t), Quat::identity(), 1e-3 * e);
    alongRate += mRate.cross(b_B_T).dot(e);
  }
  EXPECT_LT(alongError, 0.0);
  EXPECT_LT(alongRate, 0.0);
}

// Closed loop: rigid body (J of the flight parameters), field = the on-board model, eq. 86
// compensation exact, eq. 63 variable part as a 600 s Gauss-Markov process at the plant's bound.
// From 20 deg and 0.01 rad/s: the second orbit's mean pointing error must be below the JNANAM
// sunlit floor of 1.66 deg per axis (knowledge is perfect here; the bus figures are in results.md).
TEST(FlightMagneticLqr, ClosedLoopConvergesFrom20DegAgainstTheResidualDipole) {
  Rig rig;
  ControlParameters p;
  ActuatorParameters a;
  a.saturation = SaturationMethod::DirectionPreserving;
  MagneticLqr lqr;
  const Vec3 J = p.inertiaDiag_kgm2;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vec3 bound = a.residualDipole_Am2.cwiseAbs() / 9.0;  // eq. 63
  const double tau = 600.0;
  Vec3 mVar = Vec3::Zero();

  const EphemerisState& s0 = rig.at(0.0);
  const OrbitFrameState o0 = jnanamOrbitFrame(s0.r_I_m, s0.v_I_mps);
  Quat q_BI = multiply(fromRotationVector(Vec3::Constant(20.0 * M_PI / 180.0 / std::sqrt(3.0))), o0.q_OI);
  Vec3 w_B = Vec3(1.0, -1.0, 1.0) * (0.01 / std::sqrt(3.0));

  const double orbit_s = 5668.0;
  double sumAxis = 0.0, sumAngle = 0.0;
  int count = 0;
  for (int k = 0; k < static_cast<int>(2.0 * orbit_s / kPeriod_s); ++k) {
    const double t = k * kPeriod_s;
    const EphemerisState& s = rig.at(t);
    const OrbitFrameState of = jnanamOrbitFrame(s.r_I_m, s.v_I_mps);
    const auto [q_TB, m] = lqrCycle(lqr, rig, t, of, Quat::identity(), q_BI, w_B, p, a, Vec3::Ones());
    const double decay = std::exp(-kPeriod_s / tau);
    for (int i = 0; i < 3; ++i) {
      mVar[i] = mVar[i] * decay + bound[i] / 3.0 * std::sqrt(1.0 - decay * decay) * n01(rng);
      mVar[i] = std::clamp(mVar[i], -bound[i], bound[i]);
    }
    const Vec3 b_B_T = rotate(q_BI, s.magField_I_T);
    const Vec3 torque = (m + mVar).cross(b_B_T) - w_B.cross(Vec3(J.cwiseProduct(w_B)));
    w_B += kPeriod_s * torque.cwiseQuotient(J);
    q_BI = propagate(q_BI, w_B, kPeriod_s);
    if (t >= orbit_s) {
      const Vec3 theta = toRotationVector(positiveScalar(q_TB));
      sumAxis += theta.cwiseAbs().mean();
      sumAngle += theta.norm();
      ++count;
    }
  }
  const double meanAxisDeg = sumAxis / count * 180.0 / M_PI;
  const double meanAngleDeg = sumAngle / count * 180.0 / M_PI;
  RecordProperty("second_orbit_mean_axis_deg", std::to_string(meanAxisDeg));
  RecordProperty("second_orbit_mean_angle_deg", std::to_string(meanAngleDeg));
  EXPECT_LT(meanAxisDeg, 1.66);
  EXPECT_LT(meanAngleDeg, 3.0);
  EXPECT_EQ(lqr.counters().predictionFailures, 0U);
}

// lqrErrorDynamics against the textbook libration of a rigid body in a circular orbit (Wie, "Space
// Vehicle Dynamics and Control", sec. 7.3: roll 1 along track, pitch 2 orbit normal, yaw 3 nadir):
// pitch s^2 + 3 w0^2 (J1 - J3) / J2 = 0; roll/yaw s^4 + (1 + 3 k1 + k1 k3) w0^2 s^2 + 4 k1 k3 w0^4 = 0,
// k1 = (J2 - J3) / J1, k3 = (J2 - J1) / J3. In the JNANAM orbit frame yaw is X, pitch Y, roll Z. The
// eigenvalues do not depend on the axes' signs, so this checks the model independently of conventions.
TEST(FlightMagneticLqr, ErrorDynamicsHaveTheTextbookGravityGradientLibrationFrequencies) {
  const double w0 = 1.1e-3;
  const double jYaw = 2.0e-3, jPitch = 4.0e-3, jRoll = 3.0e-3;  // Lagrange region: stable, all imaginary
  const Eigen::Matrix<double, 6, 6> a = lqrErrorDynamics(Vec3(jYaw, jPitch, jRoll), Mat3::Identity(), w0, true);
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(a);
  std::vector<double> freq;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(es.eigenvalues()[i].real(), 0.0, 1e-9);
    if (es.eigenvalues()[i].imag() > 0.0) freq.push_back(es.eigenvalues()[i].imag());
  }
  ASSERT_EQ(freq.size(), 3U);
  const double k1 = (jPitch - jYaw) / jRoll, k3 = (jPitch - jRoll) / jYaw;
  const double bq = (1.0 + 3.0 * k1 + k1 * k3) * w0 * w0, cq = 4.0 * k1 * k3 * w0 * w0 * w0 * w0;
  std::vector<double> expected{std::sqrt(3.0 * w0 * w0 * (jRoll - jYaw) / jPitch),
                               std::sqrt((bq - std::sqrt(bq * bq - 4.0 * cq)) / 2.0),
                               std::sqrt((bq + std::sqrt(bq * bq - 4.0 * cq)) / 2.0)};
  std::sort(freq.begin(), freq.end());
  std::sort(expected.begin(), expected.end());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(freq[static_cast<std::size_t>(i)], expected[static_cast<std::size_t>(i)], 1e-9);

  // Pegasus's inertia (eq. 4.1) with its long axis along track (thesis frame: body x = roll): pitch is
  // gravity-gradient unstable (J1 < J3), one real eigenvalue pair +-w0 sqrt(3 (J3 - J1) / J2).
  const Mat3 R_TO_pegasus = toDcm(pegasusFromJnanamOrbitFrame());  // T: x along track, z nadir
  const Eigen::Matrix<double, 6, 6> ap = lqrErrorDynamics(Vec3(2.7e-3, 8.3e-3, 8.3e-3), R_TO_pegasus, w0, true);
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> esp(ap);
  double maxReal = 0.0;
  for (int i = 0; i < 6; ++i) maxReal = std::max(maxReal, esp.eigenvalues()[i].real());
  EXPECT_NEAR(maxReal, w0 * std::sqrt(3.0 * (8.3e-3 - 2.7e-3) / 8.3e-3), 1e-9);

  // Without orbit dynamics: the double integrator, all eigenvalues zero.
  const Eigen::Matrix<double, 6, 6> a0 = lqrErrorDynamics(Vec3(jYaw, jPitch, jRoll), Mat3::Identity(), w0, false);
  EXPECT_EQ(a0.bottomRows<3>().norm(), 0.0);
  EXPECT_EQ((a0.topRightCorner<3, 3>() - Mat3::Identity()).norm(), 0.0);
}

// Pegasus (eq. 4.1 inertia, table 4.6 coil limits) held in the thesis's orbital frame (x along track,
// z nadir), where the gravity gradient makes pitch unstable (J_x < J_z): a rigid body with the exact
// gravity-gradient torque 3 mu / r^3 r_B x J r_B, from 20 deg and 2e-3 rad/s. With the gravity
// gradient in the LQR's model (control.lqrOrbitDynamics) every axis must stay within the thesis's
// +-10 deg over the third orbit; the double integrator's figures are recorded next to it.
struct PegasusLoopResult {
  double meanAxisDeg{0.0};
  double maxAxisDeg{0.0};
  double saturatedFraction{0.0};  // cycles with a coil at its limit, third orbit
};

// gyroSigma: white noise on the rate the LQR sees [rad/s per 10 Hz sample]; rateFilterTau: the
// LqrRateFilter's time constant (0: the noisy rate itself).
PegasusLoopResult pegasusLoop(bool orbitDynamics, double gyroSigma_radps = 0.0, double rateFilterTau_s = 0.0) {
  Rig rig;
  ControlParameters p;
  p.inertiaDiag_kgm2 = Vec3(2.70e-3, 8.30e-3, 8.30e-3);
  p.lqrOrbitDynamics = orbitDynamics;
  ActuatorParameters a;
  a.saturation = SaturationMethod::DirectionPreserving;
  a.maxDipole_Am2 = Vec3(0.0402651, 0.138138, 0.138138);
  a.residualDipole_Am2.setZero();
  MagneticLqr lqr;
  const Vec3 J = p.inertiaDiag_kgm2;
  const Quat q_TO = pegasusFromJnanamOrbitFrame();
  const double mu = 3.986004418e14;

  const EphemerisState& s0 = rig.at(0.0);
  const OrbitFrameState o0 = jnanamOrbitFrame(s0.r_I_m, s0.v_I_mps);
  Quat q_BI = multiply(fromRotationVector(Vec3::Constant(20.0 * M_PI / 180.0 / std::sqrt(3.0))), multiply(q_TO, o0.q_OI));
  Vec3 w_B = Vec3(1.0, -1.0, 1.0) * (2e-3 / std::sqrt(3.0));
  const double orbit_s = 5668.0;
  PegasusLoopResult r;
  int count = 0;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  LqrRateFilter filter;
  Vec3 lastTorque_B = Vec3::Zero();
  for (int k = 0; k < static_cast<int>(3.0 * orbit_s / kPeriod_s); ++k) {
    const double t = k * kPeriod_s;
    const EphemerisState& s = rig.at(t);
    const OrbitFrameState of = jnanamOrbitFrame(s.r_I_m, s.v_I_mps);
    Vec3 wSeen_B = w_B;
    if (gyroSigma_radps > 0.0) {
      // The filter works on omega_BT; the target rate is common to truth and measurement, so filtering
      // the body rate with the same feed-forward is the same filter.
      const Vec3 meas = w_B + gyroSigma_radps * Vec3(noise(rng), noise(rng), noise(rng));
      wSeen_B = filter.update(meas, true, lastTorque_B, J, kPeriod_s, rateFilterTau_s);
    }
    const auto [q_TB, m] = lqrCycle(lqr, rig, t, of, q_TO, q_BI, wSeen_B, p, a, a.maxDipole_Am2);
    const Vec3 b_B_T = rotate(q_BI, s.magField_I_T);
    lastTorque_B = m.cross(b_B_T);
    const double rn = s.r_I_m.norm();
    const Vec3 rHat_B = rotate(q_BI, Vec3(s.r_I_m / rn));
    const Vec3 gg = 3.0 * mu / (rn * rn * rn) * rHat_B.cross(Vec3(J.cwiseProduct(rHat_B)));
    const Vec3 torque = m.cross(b_B_T) + gg - w_B.cross(Vec3(J.cwiseProduct(w_B)));
    w_B += kPeriod_s * torque.cwiseQuotient(J);
    q_BI = propagate(q_BI, w_B, kPeriod_s);
    if (t >= 2.0 * orbit_s) {
      const Vec3 theta = toRotationVector(positiveScalar(q_TB)).cwiseAbs() * (180.0 / M_PI);
      r.meanAxisDeg += theta.mean();
      r.maxAxisDeg = std::max(r.maxAxisDeg, theta.maxCoeff());
      if ((m.cwiseAbs() - 0.999 * a.maxDipole_Am2).maxCoeff() >= 0.0) r.saturatedFraction += 1.0;
      ++count;
    }
  }
  r.meanAxisDeg /= count;
  r.saturatedFraction /= count;
  return r;
}

TEST(FlightMagneticLqr, PegasusInItsOrbitalFrameStaysWithin10DegWithTheGravityGradientModel) {
  const PegasusLoopResult with = pegasusLoop(true);
  const PegasusLoopResult without = pegasusLoop(false);
  RecordProperty("with_gg_mean_axis_deg", std::to_string(with.meanAxisDeg));
  RecordProperty("with_gg_max_axis_deg", std::to_string(with.maxAxisDeg));
  RecordProperty("double_integrator_mean_axis_deg", std::to_string(without.meanAxisDeg));
  RecordProperty("double_integrator_max_axis_deg", std::to_string(without.maxAxisDeg));
  std::printf("third orbit per-axis error: with gravity gradient mean %.2f max %.2f deg; double integrator mean %.2f max %.2f deg\n",
              with.meanAxisDeg, with.maxAxisDeg, without.meanAxisDeg, without.maxAxisDeg);
  EXPECT_LT(with.maxAxisDeg, 10.0);
  EXPECT_LT(with.meanAxisDeg, without.meanAxisDeg);
}

// The same loop with the Pegasus gyro's noise on the LQR's rate (0.0181 deg/s/sqrt(Hz), ~1e-3 rad/s
// per 10 Hz sample, config/spacecraft/pegasus.toml): the LQR's rate gain turns it into a dipole that
// flips sign every cycle at the coil limit, and the random torque walks the roll axis (no gravity-
// gradient stiffness with J_y = J_z). The rate filter (rate_filter.hpp) with the commanded torque fed
// forward removes that (pegasus-tipoff campaigns: docs/results.md "Issue 14, session 8").
TEST(FlightMagneticLqr, PegasusGyroNoiseSaturatesTheCoilsUnlessTheRateIsFiltered) {
  const PegasusLoopResult raw = pegasusLoop(true, 1e-3, 0.0);
  const PegasusLoopResult filtered = pegasusLoop(true, 1e-3, 2.0);
  std::printf("third orbit, gyro noise 1e-3 rad/s: raw rate max %.2f deg, saturated %.2f; filtered (2 s) max %.2f deg, saturated %.2f\n",
              raw.maxAxisDeg, raw.saturatedFraction, filtered.maxAxisDeg, filtered.saturatedFraction);
  EXPECT_LT(filtered.maxAxisDeg, 10.0);
  EXPECT_LT(filtered.saturatedFraction, 0.5 * raw.saturatedFraction);
  EXPECT_LT(filtered.meanAxisDeg, raw.meanAxisDeg);
}

// The per-axis dipole weight R_ii = r (m_mean / m_max,i)^2: a coil 10x weaker than the others is asked
// for less, and a limit of zero gives finite gains that leave that coil (almost) unused. The weights
// hold in the target frame, like the whole linear plan, so this is checked at B = T (an error of
// 10 deg already rotates part of the strong coils' dipole onto body x).
TEST(FlightMagneticLqr, DipoleWeightsFollowTheCoilLimits) {
  const auto maxAbsDipole = [](const Vec3& limits) {
    Rig rig;
    ControlParameters p;
    MagneticLqr lqr;
    Vec3 peak = Vec3::Zero();
    const Quat q_TB = Quat::identity();  // rate error only
    for (int k = 0; k < 3000; ++k) {  // 300 s: the first table and ~4 minutes of gains
      const double t = k * kPeriod_s;
      rig.at(t);
      lqr.advance(rig.day, rig.frac0 + t / 86400.0, kPeriod_s, rig.eph, Quat::identity(), p, limits);
      if (!lqr.ready(rig.timeline(t))) continue;
      const Vec3 m = lqr.dipole_B_Am2(rig.timeline(t), q_TB, Vec3(1e-3, 1e-3, -1e-3));
      EXPECT_TRUE(m.allFinite());
      peak = peak.cwiseMax(m.cwiseAbs());
    }
    EXPECT_EQ(lqr.counters().predictionFailures, 0U);
    return peak;
  };
  const Vec3 equal = maxAbsDipole(Vec3(0.3, 0.3, 0.3));
  const Vec3 weakX = maxAbsDipole(Vec3(0.03, 0.3, 0.3));
  const Vec3 noX = maxAbsDipole(Vec3(0.0, 0.3, 0.3));
  ASSERT_GT(equal.x(), 0.0);
  EXPECT_LT(weakX.x(), 0.3 * equal.x());
  EXPECT_LT(noX.x(), 1e-3 * equal.x());
  EXPECT_GT(noX.y(), 0.0);
}

TEST(FlightMagneticLqr, ParametersThatStarveTheTablesAreRejected) {
  FlightParameters fp;
  EXPECT_TRUE(validate(fp).has_value());
  fp.control.lqrStepsPerCycle = 1;
  fp.control.lqrGridStep_s = 1.0;  // 5670 steps at 1 per 0.1 s cycle: 567 s, the table lasts 63 s
  const auto r = validate(fp);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ParamErrorCode::Inconsistent);
}

}  // namespace
}  // namespace adcs::flight

namespace adcs::flight {
namespace {
// Capture from large errors with perfect knowledge and no disturbance: the control law alone
// (docs/flight.md "Magnetic LQR", "Capture from large errors"). Eight starts from 30 to 170 deg, at
// rest or with up to 0.015 rad/s, on the same rigid body and field as the closed loop above. Stated
// bound: every start is within 10 deg inside one orbit (the shipped law takes 429-3923 s, the double
// integrator of lqrOrbitDynamics off 611-4146 s; the times are recorded as test properties). This is
// the floor under the bus campaigns' capture times, which add knowledge, disturbances and dispersions
// to it; the dispersed version is the next test.
TEST(FlightMagneticLqr, CapturesFromLargeErrorsWithinAnOrbitWithPerfectKnowledge) {
  const double angle_deg[] = {150, 120, 90, 60, 30, 150, 170, 100};
  const double rate_radps[] = {0, 0, 0, 0.008, 0.008, 0.005, 0.01, 0.015};
  const double orbit_s = 5668.0;
  for (int c = 0; c < 8; ++c) {
    Rig rig;
    ControlParameters p;
    ActuatorParameters a;
    a.saturation = SaturationMethod::DirectionPreserving;
    MagneticLqr lqr;
    const Vec3 J = p.inertiaDiag_kgm2;
    const EphemerisState& s0 = rig.at(0.0);
    const OrbitFrameState o0 = jnanamOrbitFrame(s0.r_I_m, s0.v_I_mps);
    const Vec3 axis = Vec3(1.0, 2.0, -1.5 + c).normalized();
    Quat q_BI = multiply(fromRotationVector(axis * angle_deg[c] * M_PI / 180.0), o0.q_OI);
    Vec3 w_B = Vec3(-1.0, 0.5 * c, 1.0).normalized() * rate_radps[c];
    double within_s = -1.0;
    for (int k = 0; k < static_cast<int>(orbit_s / kPeriod_s) && within_s < 0.0; ++k) {
      const double t = k * kPeriod_s;
      const EphemerisState& s = rig.at(t);
      const OrbitFrameState of = jnanamOrbitFrame(s.r_I_m, s.v_I_mps);
      const auto [q_TB, m] = lqrCycle(lqr, rig, t, of, Quat::identity(), q_BI, w_B, p, a, Vec3::Ones());
      if (toRotationVector(positiveScalar(q_TB)).norm() < 10.0 * M_PI / 180.0) within_s = t;
      const Vec3 b_B_T = rotate(q_BI, s.magField_I_T);
      const Vec3 torque = m.cross(b_B_T) - w_B.cross(Vec3(J.cwiseProduct(w_B)));
      w_B += kPeriod_s * torque.cwiseQuotient(J);
      q_BI = propagate(q_BI, w_B, kPeriod_s);
    }
    RecordProperty("capture_s_case" + std::to_string(c), std::to_string(within_s));
    EXPECT_GE(within_s, 0.0) << "start " << angle_deg[c] << " deg, " << rate_radps[c] << " rad/s: not within 10 deg in an orbit";
  }
}

// Capture from large errors against the plant's dispersions (docs/flight.md "Capture from large
// errors"): random starts from 30 to 175 deg and 0 to 0.015 rad/s, each with its own plant: inertia 5 %
// per principal moment away from the flight's J, a constant dipole that eq. 86 does not know (sigma
// 0.005 A m^2 per axis, jnanam-nominal's [dispersions]) and the eq. 63 Gauss-Markov part. The flight
// side is ControlStage::pointLqr's: rate damping before the first table and above lqrRateLimit.
struct CaptureStats {
  double settledMean_s{0.0};   // mean over starts of the last time above 10 deg (1.5 orbits if never)
  double settledMax_s{0.0};
  int returnedAbove12{0};      // starts that were within 10 deg and came back above 12 deg
  double tailMeanAxis_deg{0};  // mean over starts of the last half orbit's mean per-axis error
  int neverWithin10{0};
};

CaptureStats captureFromLargeErrors(const ControlParameters& p, int starts, unsigned seed) {
  const double orbit_s = 5668.0;
  const double duration_s = 1.5 * orbit_s;
  std::mt19937 startRng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  CaptureStats st;
  for (int c = 0; c < starts; ++c) {
    const double angle_rad = (30.0 + 145.0 * u01(startRng)) * M_PI / 180.0;
    const double rate_radps = 0.015 * u01(startRng);
    const Vec3 axis = Vec3(n01(startRng), n01(startRng), n01(startRng)).normalized();
    const Vec3 rateAxis = Vec3(n01(startRng), n01(startRng), n01(startRng)).normalized();
    std::mt19937 rng(seed * 1000U + static_cast<unsigned>(c));
    const Vec3 J = p.inertiaDiag_kgm2.cwiseProduct(Vec3(1.0 + 0.05 * n01(rng), 1.0 + 0.05 * n01(rng), 1.0 + 0.05 * n01(rng)));
    const Vec3 mUnknown = 0.005 * Vec3(n01(rng), n01(rng), n01(rng));
    Rig rig;
    ActuatorParameters a;
    a.saturation = SaturationMethod::DirectionPreserving;
    MagneticLqr lqr;
    const Vec3 bound = a.residualDipole_Am2.cwiseAbs() / 9.0;  // eq. 63
    Vec3 mVar = Vec3::Zero();
    const EphemerisState& s0 = rig.at(0.0);
    Quat q_BI = multiply(fromRotationVector(axis * angle_rad), jnanamOrbitFrame(s0.r_I_m, s0.v_I_mps).q_OI);
    Vec3 w_B = rateAxis * rate_radps;
    bool within = false, returned = false;
    double lastAbove_s = 0.0, tailSum = 0.0;
    int tailCount = 0;
    for (int k = 0; k < static_cast<int>(duration_s / kPeriod_s); ++k) {
      const double t = k * kPeriod_s;
      const EphemerisState& s = rig.at(t);
      const OrbitFrameState of = jnanamOrbitFrame(s.r_I_m, s.v_I_mps);
      auto [q_TB, m] = lqrCycle(lqr, rig, t, of, Quat::identity(), q_BI, w_B, p, a, Vec3::Ones());
      const Vec3 b_B_T = rotate(q_BI, s.magField_I_T);
      const Vec3 w_BT_B = w_B - rotate(q_BI, of.omega_OI_I_radps);
      const bool table = lqr.ready(rig.timeline(t));
      if (!table || w_BT_B.norm() > p.lqrRateLimit_radps) {
        const double k_Nms = table ? p.lqrRateLimitDamping_Nms : p.lqrFallbackDamping_Nms;
        m = saturateDipole(Vec3(k_Nms * w_BT_B.cross(b_B_T) / b_B_T.squaredNorm()), a).dipole_B_Am2;
      }
      const Vec3 theta = toRotationVector(positiveScalar(q_TB));
      const double err_deg = theta.norm() * 180.0 / M_PI;
      if (err_deg < 10.0) within = true;
      if (err_deg >= 10.0) lastAbove_s = t;
      if (within && err_deg > 12.0) returned = true;
      if (t >= duration_s - 0.5 * orbit_s) {
        tailSum += theta.cwiseAbs().mean() * 180.0 / M_PI;
        ++tailCount;
      }
      const double decay = std::exp(-kPeriod_s / 600.0);
      for (int i = 0; i < 3; ++i) {
        mVar[i] = std::clamp(mVar[i] * decay + bound[i] / 3.0 * std::sqrt(1.0 - decay * decay) * n01(rng), -bound[i], bound[i]);
      }
      const Vec3 torque = (m + mVar + mUnknown).cross(b_B_T) - w_B.cross(Vec3(J.cwiseProduct(w_B)));
      w_B += kPeriod_s * torque.cwiseQuotient(J);
      q_BI = propagate(q_BI, w_B, kPeriod_s);
    }
    st.settledMean_s += lastAbove_s / starts;
    st.settledMax_s = std::max(st.settledMax_s, lastAbove_s);
    st.returnedAbove12 += returned ? 1 : 0;
    st.neverWithin10 += within ? 0 : 1;
    st.tailMeanAxis_deg += tailSum / tailCount / starts;
  }
  return st;
}

// The orbit-rate model (lqrOrbitDynamics on, docs/flight.md "Capture from large errors") against the
// double integrator it replaced (lqrOrbitDynamics off), on the same 24 starts and plants (seed 11).
// Measured: settled for good (last time above 10 deg) after 3197 s on average against 4362 s; 2 of 24
// starts back above 12 deg once within 10 against 10; last half orbit 1.77 deg per axis against
// 2.47 deg. The bounds sit between the two, and the test checks that the old law fails each of them.
TEST(FlightMagneticLqr, CapturesCleanlyFromLargeErrorsAgainstThePlantDispersions) {
  ControlParameters shipped;
  shipped.lqrOrbitDynamics = true;  // the orbit-rate model (not yet the JNANAM default, docs/flight.md)
  const CaptureStats now = captureFromLargeErrors(shipped, 24, 11);
  ControlParameters old = shipped;
  old.lqrOrbitDynamics = false;
  const CaptureStats before = captureFromLargeErrors(old, 24, 11);
  for (const auto& [name, st] : {std::pair{"shipped", now}, std::pair{"double_integrator", before}}) {
    RecordProperty(std::string(name) + "_settled_mean_s", std::to_string(st.settledMean_s));
    RecordProperty(std::string(name) + "_settled_max_s", std::to_string(st.settledMax_s));
    RecordProperty(std::string(name) + "_returned_above_12deg", std::to_string(st.returnedAbove12));
    RecordProperty(std::string(name) + "_tail_mean_axis_deg", std::to_string(st.tailMeanAxis_deg));
  }
  EXPECT_EQ(now.neverWithin10, 0);
  EXPECT_LT(now.settledMean_s, 3800.0);
  EXPECT_LE(now.returnedAbove12, 5);
  EXPECT_LT(now.tailMeanAxis_deg, 2.1);
  // The guard discriminates: the double integrator fails each of the three bounds.
  EXPECT_GT(before.settledMean_s, 3800.0);
  EXPECT_GT(before.returnedAbove12, 5);
  EXPECT_GT(before.tailMeanAxis_deg, 2.1);
}
}  // namespace
}  // namespace adcs::flight
