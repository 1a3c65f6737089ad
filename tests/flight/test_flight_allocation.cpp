// Torque allocation properties (JNANAM eq. 33, 38, 82-90, Algorithm 6) and PWM.
#include <random>

#include <gtest/gtest.h>

#include "adcs/flight/allocation.hpp"

using namespace adcs::flight;

TEST(FlightAllocation, ClosedFormSingleAxis) {
  // b along +Z, torque demand along +X: m = b x T / |b|^2 = +Y * T/B, and m x b = +X * T (eq. 33, 82).
  const double B = 4e-5, T = 2e-6;
  const Vec3 m = dipoleForTorque(Vec3(T, 0, 0), Vec3(0, 0, B));
  EXPECT_NEAR(m.x(), 0.0, 1e-18);
  EXPECT_NEAR(m.y(), T / B, 1e-15);
  EXPECT_NEAR(m.z(), 0.0, 1e-18);
  const Vec3 tau = m.cross(Vec3(0, 0, B));
  EXPECT_NEAR(tau.x(), T, 1e-20);
  // The component along b is removed (eq. 38).
  const Vec3 p = projectNormalToField(Vec3(1, 2, 3), Vec3(0, 0, 5));
  EXPECT_DOUBLE_EQ(p.x(), 1.0);
  EXPECT_DOUBLE_EQ(p.y(), 2.0);
  EXPECT_NEAR(p.z(), 0.0, 1e-15);
}

TEST(FlightAllocation, PropertiesOnRandomDemands) {
  std::mt19937 g(5);
  std::normal_distribution<double> n(0.0, 1.0);
  ActuatorParameters p;
  p.residualCompensation = false;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 b = 3e-5 * Vec3(n(g), n(g), n(g));
    const Vec3 t = 1e-5 * Vec3(n(g), n(g), n(g));
    for (auto method : {SaturationMethod::PerAxisClip, SaturationMethod::DirectionPreserving}) {
      p.saturation = method;
      const AllocationResult a = allocateTorque(t, b, p);
      const Vec3 applied = a.dipole_B_Am2.cross(b);
      // Applied torque always normal to b.
      EXPECT_NEAR(applied.dot(b) / (applied.norm() * b.norm() + 1e-30), 0.0, 1e-9);
      // Saturation never exceeded.
      const Vec3 lim = effectiveDipoleLimit(p);
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(a.dipole_B_Am2[k]), lim[k]);
      // Unsaturated: the applied torque is exactly the projected demand.
      if (!a.saturated) {
        EXPECT_LT((applied - a.torqueProjected_B_Nm).norm(), 1e-12 * (1.0 + t.norm()));
      } else if (method == SaturationMethod::DirectionPreserving) {
        // Eq. 83: direction kept under scaling.
        EXPECT_NEAR(applied.normalized().dot(a.torqueProjected_B_Nm.normalized()), 1.0, 1e-9);
      }
    }
  }
}

TEST(FlightAllocation, ResidualDipoleCompensationEq86) {
  ActuatorParameters p;
  const AllocationResult a = allocateTorque(Vec3::Zero(), Vec3(0, 0, 3e-5), p);
  EXPECT_NEAR(a.dipole_B_Am2.x(), -0.048, 1e-15);
  EXPECT_NEAR(a.dipole_B_Am2.y(), -0.051, 1e-15);
  EXPECT_NEAR(a.dipole_B_Am2.z(), -0.047, 1e-15);
}

TEST(FlightAllocation, Algorithm6ClipsPerAxis) {
  Vec3 m(0.5, -0.1, -0.9);
  EXPECT_TRUE(clipPerAxis(m, Vec3(0.3, 0.3, 0.33)));
  EXPECT_DOUBLE_EQ(m.x(), 0.3);
  EXPECT_DOUBLE_EQ(m.y(), -0.1);
  EXPECT_DOUBLE_EQ(m.z(), -0.33);
  Vec3 s(0.6, -0.1, 0.0);
  EXPECT_TRUE(scaleToLimits(s, Vec3(0.3, 0.3, 0.33)));
  EXPECT_DOUBLE_EQ(s.x(), 0.3);
  EXPECT_DOUBLE_EQ(s.y(), -0.05);
  Vec3 ok(0.1, 0.1, 0.1);
  EXPECT_FALSE(scaleToLimits(ok, Vec3(0.3, 0.3, 0.33)));
}

TEST(FlightAllocation, CoilCurrentAndPowerEq87To90) {
  ActuatorParameters p;
  const CoilTelemetry t = coilTelemetry(Vec3(0.1, -0.2, 0.33), p);
  // Air coil (z): I = m / (N A) = 0.33 / (325 * 0.0085); P = I^2 R.
  const double iz = 0.33 / (325.0 * 0.0085);
  EXPECT_NEAR(t.current_A.z(), iz, 1e-12);
  EXPECT_NEAR(t.power_W.z(), iz * iz * 12.9, 1e-12);
  const double iy = -0.2 / (2.6944 * 700.0 * 0.000151);
  EXPECT_NEAR(t.current_A.y(), iy, 1e-12);
  EXPECT_NEAR(t.voltage_V.y(), iy * 2.7, 1e-12);
}

TEST(FlightAllocation, PwmDutyAndWindow) {
  ActuatorParameters p;  // window 0.8, JNANAM coils at 3.3 V
  // Full-duty dipoles by hand from eq. 87 and 89 (m = mu_t N A V / R), the Variables Table values:
  const double mxFull = 2.6944 * 700.0 * 0.000151 * 3.3 / 2.7;  // 0.34808 A m^2, above the 0.3 rating
  const double mzFull = 1.0 * 325.0 * 0.0085 * 3.3 / 12.9;      // 0.70669 A m^2, above the 0.33 rating
  EXPECT_NEAR(fullDutyDipole(p).x(), mxFull, 1e-12);
  EXPECT_NEAR(fullDutyDipole(p).z(), mzFull, 1e-12);
  const PwmCommand c = pwmFromDipole(Vec3(0.12, -0.3, 0.2), p);
  EXPECT_NEAR(c.dutyFraction[0], 0.12 / mxFull, 1e-12);  // 0.345, not 0.12 / 0.3
  EXPECT_EQ(c.dutyPermille[0], 345);
  EXPECT_DOUBLE_EQ(c.dutyFraction[1], -0.8);  // -0.862 limited to the actuation window
  EXPECT_EQ(c.dutyPermille[1], -800);
  EXPECT_EQ(c.dutyPermille[2], 283);  // 0.2 / 0.70669
  EXPECT_EQ(c.enableMask, 0b111);
  // The usable dipole: the rating or the window's share of full duty, whichever is lower.
  EXPECT_NEAR(effectiveDipoleLimit(p).x(), 0.8 * mxFull, 1e-12);
  EXPECT_NEAR(effectiveDipoleLimit(p).z(), 0.33, 1e-15);
}

// desaturateAlongField: the dipole's component along b makes no torque, so it may be chosen freely.
// Against a brute-force scan of that component: the same torque to rounding, the least largest ratio
// |m_i| / max_i, and an unsaturated command left exactly as it was.
TEST(FlightAllocation, DesaturatingAlongTheFieldKeepsTheTorqueAndMinimisesTheLargestRatio) {
  const Vec3 limits(0.0322, 0.1105, 0.1105);  // Pegasus: one PCB coil on x, two on y and z, 0.8 window
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int improved = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 b = 30e-6 * Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 m = 0.12 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = desaturateAlongField(m, b, limits);
    auto ratio = [&](const Vec3& v) { return v.cwiseAbs().cwiseQuotient(limits).maxCoeff(); };
    if (ratio(m) <= 1.0) {
      EXPECT_EQ(d, m);
      continue;
    }
    EXPECT_LT((d.cross(b) - m.cross(b)).norm(), 1e-12 * m.norm() * b.norm());
    // Brute force over the along-b component.
    const Vec3 bh = b.normalized();
    const Vec3 p = m - bh * bh.dot(m);
    double best = ratio(m);
    for (double l = -1.0; l <= 1.0; l += 1e-5) best = std::min(best, ratio(Vec3(p + l * bh)));
    EXPECT_LE(ratio(d), best + 1e-6);
    EXPECT_LE(ratio(d), ratio(m));
    if (ratio(d) < 0.9 * ratio(m)) ++improved;
  }
  EXPECT_GT(improved, 50);  // it matters for a good share of random commands, not just in corner cases
}

TEST(FlightAllocation, DesaturatingAlongTheFieldFreesAWeakCoil) {
  // b along body x + y: a command that saturates the weak x coil mostly along b is brought within all
  // limits with the torque unchanged, where eq. 83 alone would have cut the whole vector by 3.
  const Vec3 limits(0.0322, 0.1105, 0.1105);
  const Vec3 b = 30e-6 * Vec3(1.0, 1.0, 0.0).normalized();
  const Vec3 m(0.1, 0.06, 0.05);
  const Vec3 d = desaturateAlongField(m, b, limits);
  EXPECT_LE(d.cwiseAbs().cwiseQuotient(limits).maxCoeff(), 1.0);
  EXPECT_LT((d.cross(b) - m.cross(b)).norm(), 1e-18);
  // Zero field or non-finite input: nothing to choose, the command comes back.
  EXPECT_EQ(desaturateAlongField(m, Vec3::Zero(), limits), m);
}
