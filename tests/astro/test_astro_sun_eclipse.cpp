// Sun (JNANAM Algorithm 1) against Vallado's worked example and the equinox/solstice/apsides
// instants; Earth shadow (JNANAM Algorithm 2 + sunlit fraction, cylinder) against the analytic
// shadow geometry (penumbra ~8 s per transition at 500 km; conical vs cylindrical ~4 s).
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/astro/constants.hpp"
#include "adcs/astro/eclipse.hpp"
#include "adcs/astro/sun.hpp"
#include "adcs/astro/time.hpp"

namespace {

using namespace adcs::astro;

JulianDate at(int y, int mo, int d, int h, int mi, double s) { return *julianDateFromCalendar({y, mo, d, h, mi, s}); }

TEST(Sun, ValladoExample5_1) {
  // Vallado, Fundamentals of Astrodynamics, Example 5-1: 2006 Apr 2 00:00 UT1 ->
  // r_sun = 0.9771945 I + 0.1924424 J + 0.0834308 K AU (mean of date)
  auto s = sunPositionMod(at(2006, 4, 2, 0, 0, 0.0));
  ASSERT_TRUE(s);
  const Eigen::Vector3d rAu = s->unit_MOD * s->distance_au;
  EXPECT_NEAR(rAu.x(), 0.9771945, 2e-6);
  EXPECT_NEAR(rAu.y(), 0.1924424, 2e-6);
  EXPECT_NEAR(rAu.z(), 0.0834308, 2e-6);
  EXPECT_NEAR(s->unit_MOD.norm(), 1.0, 1e-15);
  EXPECT_NEAR(s->position_MOD().norm(), s->distance_m, 1e-3);
  // RA/Dec (lines 9-10) agree with the vector
  EXPECT_NEAR(std::atan2(s->unit_MOD.y(), s->unit_MOD.x()), s->rightAscension_rad, 1e-14);
  EXPECT_NEAR(std::asin(s->unit_MOD.z()), s->declination_rad, 1e-14);
}

TEST(Sun, EquinoxSolsticeAndApsides) {
  // March equinox 2000-03-20 07:35 UTC: longitude 0 within the algorithm's 0.01 deg
  auto eq = sunPositionMod(at(2000, 3, 20, 7, 35, 0.0));
  ASSERT_TRUE(eq);
  EXPECT_LT(std::fabs(std::remainder(eq->eclipticLongitude_rad, kTwoPi)) * kRadToDeg, 0.01);
  EXPECT_LT(std::fabs(eq->declination_rad) * kRadToDeg, 0.01);
  // June solstice 2000-06-21 01:48 UTC: declination = obliquity (23.4393 deg)
  auto sol = sunPositionMod(at(2000, 6, 21, 1, 48, 0.0));
  ASSERT_TRUE(sol);
  EXPECT_NEAR(sol->declination_rad * kRadToDeg, 23.4393, 0.01);
  EXPECT_NEAR(std::remainder(sol->eclipticLongitude_rad, kTwoPi) * kRadToDeg, 90.0, 0.01);
  // Apsides of 2026: perihelion 0.98333 AU on Jan 3, aphelion 1.01664 AU on Jul 6
  double minAu = 2.0;
  double maxAu = 0.0;
  int minDay = 0;
  int maxDay = 0;
  for (int d = 0; d < 365; ++d) {
    auto s = sunPositionMod(addSeconds(at(2026, 1, 1, 0, 0, 0.0), d * 86400.0));
    ASSERT_TRUE(s);
    if (s->distance_au < minAu) {
      minAu = s->distance_au;
      minDay = d + 1;
    }
    if (s->distance_au > maxAu) {
      maxAu = s->distance_au;
      maxDay = d + 1;
    }
  }
  EXPECT_NEAR(minAu, 0.98333, 2e-4);
  EXPECT_NEAR(maxAu, 1.01664, 2e-4);
  EXPECT_NEAR(minDay, 3, 2);
  EXPECT_NEAR(maxDay, 187, 2);  // July 6 = day 187
}

TEST(Sun, BadDatesAreTypedErrors) {
  EXPECT_EQ(sunPositionMod({std::nan(""), 0.0}).error().code, ErrorCode::NotFinite);
  EXPECT_EQ(sunPositionMod({2488069.5 + 36525.0, 0.0}).error().code, ErrorCode::OutOfRange);
}

// A circular orbit of radius r in the plane containing the Sun direction (+x at 1 AU).
struct Pass {
  double r;
  double n;
  Eigen::Vector3d sun{kAstronomicalUnit, 0.0, 0.0};
  Eigen::Vector3d pos(double t) const { return r * Eigen::Vector3d(std::cos(n * t), std::sin(n * t), 0.0); }
};

TEST(Eclipse, PenumbraDurationAndModelOffsetsAt500km) {
  const double mu = 3.986004418e14;
  Pass p{kEarthRadiusShadow + 500e3, 0.0};
  p.n = std::sqrt(mu / (p.r * p.r * p.r));
  const double period = kTwoPi / p.n;
  double penumbraStart = -1.0;
  double umbraStart = -1.0;
  double cylStart = -1.0;
  double lastFraction = 1.0;
  const double dt = 0.01;
  for (double t = 0.0; t < 0.5 * period + 600.0; t += dt) {
    auto con = shadowConical(p.pos(t), p.sun);
    auto cyl = shadowCylindrical(p.pos(t), p.sun);
    ASSERT_TRUE(con && cyl);
    if (penumbraStart < 0 && con->state != ShadowState::Sunlit) penumbraStart = t;
    if (umbraStart < 0 && con->state == ShadowState::Umbra) umbraStart = t;
    if (cylStart < 0 && cyl->state == ShadowState::Umbra) cylStart = t;
    // the fraction decreases monotonically through the entry and stays consistent with the state
    if (umbraStart < 0) {
      EXPECT_LE(con->sunFraction, lastFraction + 1e-12);
    }
    if (con->state == ShadowState::Penumbra) {
      EXPECT_GT(con->sunFraction, -1e-12);
      EXPECT_LT(con->sunFraction, 1.0 + 1e-12);
    }
    lastFraction = con->sunFraction;
  }
  ASSERT_GT(penumbraStart, 0.0);
  ASSERT_GT(umbraStart, penumbraStart);
  ASSERT_GT(cylStart, penumbraStart);
  // Analytic: the penumbra spans 2 R_sun / AU of anomaly; the cylinder edge sits (R_sun + R_e) / AU
  // after the penumbra edge (small-angle cone geometry).
  const double penumbraExpected = 2.0 * kSunRadius / kAstronomicalUnit / p.n;
  const double offsetExpected = (kSunRadius + kEarthRadiusShadow) / kAstronomicalUnit / p.n;
  std::cout << "penumbra " << umbraStart - penumbraStart << " s (analytic " << penumbraExpected
            << " s), cylinder - cone entry " << cylStart - penumbraStart << " s (analytic " << offsetExpected << " s)\n";
  EXPECT_NEAR(umbraStart - penumbraStart, penumbraExpected, 0.3);
  EXPECT_NEAR(umbraStart - penumbraStart, 8.0, 1.0);  // data README: about 8 s per transition
  EXPECT_NEAR(cylStart - penumbraStart, offsetExpected, 0.3);
  EXPECT_NEAR(cylStart - penumbraStart, 4.0, 0.6);
}

TEST(Eclipse, FractionIsContinuousAtAlgorithm2Boundaries) {
  Pass p{kEarthRadiusShadow + 500e3, 1.1e-3};
  // Find the boundaries by bisection on the Algorithm-2 state, then check the fraction there.
  auto stateAt = [&](double t) { return shadowConical(p.pos(t), p.sun)->state; };
  double lo = 1000.0;
  double hi = 2200.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stateAt(mid) == ShadowState::Sunlit ? lo : hi) = mid;
  }
  EXPECT_GT(shadowConical(p.pos(hi), p.sun)->sunFraction, 1.0 - 1e-6);  // just inside the penumbra
  const double tEntry = hi;
  lo = hi;
  hi = 2200.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stateAt(mid) == ShadowState::Umbra ? hi : lo) = mid;
  }
  EXPECT_LT(shadowConical(p.pos(lo), p.sun)->sunFraction, 1e-6);  // just before the umbra
  // Mid-penumbra about half of the solar disk is hidden (the Earth's limb is nearly straight there)
  auto mid = shadowConical(p.pos(0.5 * (tEntry + lo)), p.sun);
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->state, ShadowState::Penumbra);
  EXPECT_NEAR(mid->sunFraction, 0.5, 0.05);
  // Day side and deep night
  EXPECT_EQ(shadowConical(Eigen::Vector3d(7e6, 0, 0), p.sun)->state, ShadowState::Sunlit);
  EXPECT_EQ(shadowConical(Eigen::Vector3d(-7e6, 0, 0), p.sun)->state, ShadowState::Umbra);
  EXPECT_EQ(shadowConical(Eigen::Vector3d(-7e6, 0, 0), p.sun)->sunFraction, 0.0);
  EXPECT_EQ(shadowConical(Eigen::Vector3d(0, 7e6, 0), p.sun)->sunFraction, 1.0);
}

TEST(Eclipse, BadInputsAreTypedErrors) {
  const Eigen::Vector3d sun(kAstronomicalUnit, 0, 0);
  EXPECT_EQ(shadowConical(Eigen::Vector3d::Zero(), sun).error().code, ErrorCode::ZeroVector);
  EXPECT_EQ(shadowConical(Eigen::Vector3d(NAN, 0, 0), sun).error().field, "r_I");
  EXPECT_EQ(shadowConical(Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d::Zero()).error().field, "rSun_I");
  EXPECT_EQ(shadowConical(Eigen::Vector3d(6e6, 0, 0), sun).error().code, ErrorCode::OutOfRange);
  EXPECT_EQ(shadowConical(Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d(1, 0, 0)).error().field, "rSun_I");
  EXPECT_EQ(shadowCylindrical(Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d::Zero()).error().code, ErrorCode::ZeroVector);
  EXPECT_EQ(shadowCylindrical(Eigen::Vector3d(7e6, 0, 0), Eigen::Vector3d(NAN, 0, 0)).error().code, ErrorCode::NotFinite);
}

}  // namespace
