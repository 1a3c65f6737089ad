// The sun gates at the photodiodes' field-of-view edge (sun_gate.hpp, issue 14 item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "adcs/flight/parameters.hpp"
#include "adcs/flight/sensor_processing.hpp"
#include "adcs/flight/sun_gate.hpp"

using namespace adcs::flight;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFov = 60.0 * kDeg;  // "Coarse Sun Sensor" table

// The plant's photodiode: I = I_s cos(theta) inside the +-60 deg cut, 0 outside (docs/plant.md), no albedo.
std::array<double, 6> currents(const Vec3& s_B, double fullSun_A) {
  std::array<double, 6> c{};
  const auto& n = photodiodeNormals_B();
  for (std::size_t f = 0; f < 6; ++f) {
    const double cs = n[f].dot(s_B);
    c[f] = cs >= std::cos(kFov) ? fullSun_A * cs : 0.0;
  }
  return c;
}
}  // namespace

TEST(SunGate, TheEclipseExitOfTheMainJobIsAtTheEdge) {
  // jnanam-commissioning, t = 21965 s (docs/results.md "Diagnosis"): the truth sun in B, +Z at 62 deg.
  const Vec3 s = Vec3(0.247, 0.846, 0.473).normalized();
  EXPECT_TRUE(sunNearFovEdge(s, kFov, 0.1));
  EXPECT_FALSE(sunNearFovEdge(s, kFov, 0.01));  // 2.2 deg from the edge
  EXPECT_FALSE(sunNearFovEdge(s, kFov, 0.0));   // disabled
  EXPECT_FALSE(sunNearFovEdge(Vec3(0, 1, 0), kFov, 0.1));  // every face at 0 or 90 deg
  EXPECT_FALSE(sunNearFovEdge(Vec3(0, 0, 0), kFov, 0.1));  // no direction
  EXPECT_FALSE(sunNearFovEdge(Vec3(NAN, 0, 1), kFov, 0.1));
  // Exactly at the edge of +X, and 5 deg inside it with a 6 deg margin.
  EXPECT_TRUE(sunNearFovEdge(Vec3(std::cos(kFov), std::sin(kFov), 0), kFov, 1e-3));
  EXPECT_TRUE(sunNearFovEdge(Vec3(std::cos(55 * kDeg), std::sin(55 * kDeg), 0), kFov, 6 * kDeg));
  EXPECT_FALSE(sunNearFovEdge(Vec3(std::cos(55 * kDeg), std::sin(55 * kDeg), 0), kFov, 4 * kDeg));
}

TEST(SunGate, MarginGrowsWithTheAttitudeSigma) {
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.1, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.1, 0.005), 0.115);
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.0, 0.02), 0.0);  // the gate off stays off
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.1, NAN), 0.1);
}

TEST(SunGate, TheSigmaTermIsCappedSoTheGateCannotLockItselfOut) {
  // A large sigma (3 deg after an eclipse, 0.1 rad right after Wahba) must not widen the band around the
  // six edges to most of the sphere: the margin stops at the fixed margin + kMaxFovEdgeSigmaTerm_rad.
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.02, 0.1), 0.02 + kMaxFovEdgeSigmaTerm_rad);
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.02, 3 * kDeg), 0.02 + kMaxFovEdgeSigmaTerm_rad);
  EXPECT_DOUBLE_EQ(fovEdgeMargin_rad(0.02, 1e3), 0.02 + kMaxFovEdgeSigmaTerm_rad);
  // The eclipse exit of the main job (sun 2.2 deg outside +Z's edge, 3 deg knowledge error) is still gated
  // with the default 0.02 rad margin at the cap.
  const Vec3 s = Vec3(0.247, 0.846, 0.473).normalized();
  EXPECT_TRUE(sunNearFovEdge(s, kFov, fovEdgeMargin_rad(0.02, 3 * kDeg)));
  // A sun direction 4 deg inside every edge band is never skipped, whatever sigma says: +X at 56 deg.
  const Vec3 inside(std::cos(56 * kDeg), std::sin(56 * kDeg), 0);
  EXPECT_FALSE(sunNearFovEdge(inside, kFov, fovEdgeMargin_rad(0.02, 0.1)));
}

TEST(SunGate, WahbaRefusesTheSingleFaceVectorOfTheEclipseExit) {
  SensorParameters p;
  p.cssFullSunCurrent_A = 1.2862e-4;
  const Vec3 s = Vec3(0.247, 0.846, 0.473).normalized();
  const SunVectorResult r = sunVectorFromCurrents(currents(s, p.cssFullSunCurrent_A), p);
  ASSERT_TRUE(r.lit);
  EXPECT_GT(std::acos(r.sun_B.dot(s)) / kDeg, 30.0);  // the raw vector: +Y, 32 deg off
  EXPECT_FALSE(sunFitForWahba(r.intensity, 0.97));
  EXPECT_TRUE(sunFitForWahba(r.intensity, 0.0));  // disabled
  EXPECT_FALSE(sunFitForWahba(NAN, 0.97));
}

TEST(SunGate, AcceptedWahbaVectorsAreWithinTheStatedBound) {
  // Over random sun directions with the plant's FOV cut: every vector the gate accepts is within
  // asin(sqrt(1 - 0.97^2)) = 14.1 deg of the truth, and the gate accepts a useful share of them.
  SensorParameters p;
  p.cssFullSunCurrent_A = 1.2862e-4;
  const double minIntensity = 0.97;
  const double bound = std::asin(std::sqrt(1.0 - minIntensity * minIntensity));
  std::mt19937_64 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  int accepted = 0, total = 20000;
  double worst = 0.0, worstRefused = 0.0;
  for (int i = 0; i < total; ++i) {
    const Vec3 s = Vec3(n(rng), n(rng), n(rng)).normalized();
    const SunVectorResult r = sunVectorFromCurrents(currents(s, p.cssFullSunCurrent_A), p);
    if (!r.lit) continue;
    const double err = std::acos(std::clamp(r.sun_B.dot(s), -1.0, 1.0));
    if (sunFitForWahba(r.intensity, minIntensity)) {
      ++accepted;
      worst = std::max(worst, err);
    } else {
      worstRefused = std::max(worstRefused, err);
    }
  }
  EXPECT_LE(worst, bound + 1e-9);
  EXPECT_GT(worstRefused, 25 * kDeg);  // what the gate keeps out
  EXPECT_GT(accepted, total / 4);      // the sun is not refused most of the time
  std::printf("accepted %d of %d, worst accepted %.2f deg (bound %.2f), worst refused %.2f deg\n", accepted, total,
              worst / kDeg, bound / kDeg, worstRefused / kDeg);
}
