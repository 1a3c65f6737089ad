// Frames: TEME <-> pseudo-Earth-fixed, WGS-84 geodetic (Vallado Example 3-3), NED, and the JNANAM and
// Pegasus orbit frames against the seeds' element formulas and eq. (2.17c) of the Pegasus thesis.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "adcs/astro/constants.hpp"
#include "adcs/astro/frames.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/orbit_frame.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/tle.hpp"

namespace {

using namespace adcs::astro;

TEST(Frames, TemeToEcefRotatesByGmst) {
  const double th = 90.0 * kDegToRad;
  const Eigen::Matrix3d dcm = dcmEcefFromTeme(th);
  EXPECT_LT((dcm * dcm.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // The vernal equinox direction lies at east longitude -GMST.
  EXPECT_LT((dcm * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  const Eigen::Vector3d r_I_m(7000e3, 1000e3, 2000e3);
  const Eigen::Vector3d v_I_mps(-1000.0, 7000.0, 500.0);
  const double g = 1.234;
  const Eigen::Vector3d r_E_m = ecefFromTemePosition(r_I_m, g);
  const Eigen::Vector3d v_E_mps = ecefFromTemeVelocity(r_I_m, v_I_mps, g);
  EXPECT_LT((temeFromEcefPosition(r_E_m, g) - r_I_m).norm(), 1e-8);
  EXPECT_LT((temeFromEcefVelocity(r_E_m, v_E_mps, g) - v_I_mps).norm(), 1e-10);
  // A point at rest on the Earth moves eastward at omega x r in TEME.
  const Eigen::Vector3d site_E(6378137.0, 0.0, 0.0);
  const Eigen::Vector3d vSite_I = temeFromEcefVelocity(site_E, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR(vSite_I.y(), kEarthRotationRate * 6378137.0, 1e-9);
  EXPECT_NEAR(vSite_I.x(), 0.0, 1e-12);
}

TEST(Frames, GeodeticValladoExample3_3) {
  // r_ECEF = (6524.834, 6862.875, 6448.296) km -> 34.352496 deg, 46.4464 deg, 5085.22 km
  auto g = geodeticFromEcef(Eigen::Vector3d(6524.834e3, 6862.875e3, 6448.296e3));
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->latitude_rad * kRadToDeg, 34.352496, 1e-6);
  EXPECT_NEAR(g->longitude_rad * kRadToDeg, 46.4464, 1e-4);
  EXPECT_NEAR(g->height_m, 5085.22e3, 10.0);
}

TEST(Frames, GeodeticRoundTripAndLimits) {
  for (double lat_deg : {-90.0, -60.0, 0.0, 0.1, 45.0, 89.999, 90.0}) {
    for (double h : {-100.0, 0.0, 500e3, 36000e3}) {
      const Geodetic in{lat_deg * kDegToRad, 1.0, h};
      auto r = ecefFromGeodetic(in);
      ASSERT_TRUE(r);
      auto out = geodeticFromEcef(*r);
      ASSERT_TRUE(out);
      EXPECT_NEAR(out->latitude_rad, in.latitude_rad, 1e-12) << lat_deg << " " << h;
      EXPECT_NEAR(out->height_m, h, 1e-6) << lat_deg << " " << h;
    }
  }
  // WGS-84 polar radius b = a (1 - f) = 6356752.314245 m
  auto pole = ecefFromGeodetic({kPi / 2, 0.0, 0.0});
  ASSERT_TRUE(pole);
  EXPECT_NEAR(pole->z(), 6356752.314245, 1e-6);
  EXPECT_EQ(geodeticFromEcef(Eigen::Vector3d::Zero()).error().code, ErrorCode::ZeroVector);
  EXPECT_EQ(geodeticFromEcef(Eigen::Vector3d(NAN, 0, 0)).error().code, ErrorCode::NotFinite);
  EXPECT_EQ(ecefFromGeodetic({2.0, 0.0, 0.0}).error().field, "latitude");
  EXPECT_EQ(geocentricFromEcef(Eigen::Vector3d::Zero()).error().field, "r_E");
}

TEST(Frames, NedAxes) {
  // At (0, 0): north = +z_E, east = +y_E, down = -x_E (JNANAM "NED to ECEF" matrix columns).
  const Eigen::Matrix3d ne = dcmNedFromEcef(0.0, 0.0);
  EXPECT_LT((ne * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((ne * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((ne * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  const double lat = 0.7;
  const double lon = -1.3;
  const Eigen::Matrix3d en = dcmEcefFromNed(lat, lon);
  // JNANAM R_NE written out element by element
  Eigen::Matrix3d seed;
  seed << -std::sin(lat) * std::cos(lon), -std::sin(lon), -std::cos(lat) * std::cos(lon),  //
      -std::sin(lat) * std::sin(lon), std::cos(lon), -std::cos(lat) * std::sin(lon),       //
      std::cos(lat), 0.0, -std::sin(lat);
  EXPECT_LT((en - seed).norm(), 1e-15);
  EXPECT_NEAR(en.determinant(), 1.0, 1e-15);
}

TEST(OrbitFrame, EquatorialCircularAxes) {
  const Eigen::Vector3d r(7000e3, 0, 0);
  const double v = std::sqrt(3.986004418e14 / 7000e3);
  const Eigen::Vector3d vel(0, v, 0);
  auto j = orbitFrame(r, vel, OrbitConvention::Jnanam);
  ASSERT_TRUE(j);
  // JNANAM: X nadir (-x), Z along velocity (+y), Y = Z x X (+z)
  EXPECT_LT((j->dcm_OI.row(0) - Eigen::RowVector3d(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((j->dcm_OI.row(1) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((j->dcm_OI.row(2) - Eigen::RowVector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_NEAR(j->omega_OI_O_radps.y(), v / 7000e3, 1e-15);
  auto p = orbitFrame(r, vel, OrbitConvention::Pegasus);
  ASSERT_TRUE(p);
  // Pegasus: x flight (+y), z nadir (-x), y = -orbit normal (-z)
  EXPECT_LT((p->dcm_OI.row(0) - Eigen::RowVector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((p->dcm_OI.row(1) - Eigen::RowVector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((p->dcm_OI.row(2) - Eigen::RowVector3d(-1, 0, 0)).norm(), 1e-15);
  EXPECT_NEAR(p->omega_OI_O_radps.y(), -v / 7000e3, 1e-15);
  for (const auto* f : {&*j, &*p}) {
    EXPECT_NEAR(f->dcm_OI.determinant(), 1.0, 1e-14);
    const Eigen::Vector3d any(0.3, -0.4, 0.8);
    EXPECT_LT((f->q_OI * any - f->dcm_OI * any).norm(), 1e-14);
    EXPECT_GE(f->q_OI.w(), 0.0);
  }
}

TEST(OrbitFrame, MatchesSeedElementFormulas) {
  const double raan = 0.6;
  const double incl = 97.4 * kDegToRad;
  const double u = 2.1;
  // Position and velocity of a circular orbit from the same angles
  const Eigen::Matrix3d pqw = (Eigen::AngleAxisd(raan, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(incl, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(u, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
  const Eigen::Vector3d r = pqw * Eigen::Vector3d(6878e3, 0, 0);
  const Eigen::Vector3d v = pqw * Eigen::Vector3d(0, 7612.0, 0);
  for (auto conv : {OrbitConvention::Jnanam, OrbitConvention::Pegasus}) {
    auto f = orbitFrame(r, v, conv);
    ASSERT_TRUE(f);
    EXPECT_LT((f->dcm_OI - dcmOrbitFromElements(raan, incl, u, conv)).norm(), 1e-14);
  }
  // Pegasus eq. (2.17a-b) evaluated literally: R_OI = (Rz(Omega) Rx(i) Rz(nu) R_B)^T
  Eigen::Matrix3d rB;
  rB << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d pegasus = (pqw * rB).transpose();
  EXPECT_LT((pegasus - dcmOrbitFromElements(raan, incl, u, OrbitConvention::Pegasus)).norm(), 1e-14);
}

TEST(OrbitFrame, RateMatchesFiniteDifferenceOfRotation) {
  // Pegasus eq. (2.17c): [omega_OI x] = -dR_OI/dt R_OI^T, along a real SGP4 trajectory (JNANAM SSO TLE).
  auto tle = parseTle("1 69696U 16025E   23183.00000000  .00002000  00000-0  49111-4 0  6963",
                      "2 69696  97.3759 191.5890 0001000   0.0000   0.0000 15.24261762696964");
  ASSERT_TRUE(tle);
  auto sat = Sgp4::create(*tle);
  ASSERT_TRUE(sat);
  const double dt = 0.5;  // s
  auto s0 = sat->propagate(30.0);
  auto s1 = sat->propagate(30.0 + dt / 60.0);
  auto sm = sat->propagate(30.0 - dt / 60.0);
  ASSERT_TRUE(s0 && s1 && sm);
  for (auto conv : {OrbitConvention::Jnanam, OrbitConvention::Pegasus}) {
    auto f0 = orbitFrame(s0->r_I_m, s0->v_I_mps, conv);
    auto f1 = orbitFrame(s1->r_I_m, s1->v_I_mps, conv);
    auto fm = orbitFrame(sm->r_I_m, sm->v_I_mps, conv);
    ASSERT_TRUE(f0 && f1 && fm);
    const Eigen::Matrix3d rdot = (f1->dcm_OI - fm->dcm_OI) / (2.0 * dt);
    const Eigen::Matrix3d skew = -rdot * f0->dcm_OI.transpose();
    const Eigen::Vector3d omega(skew(2, 1), skew(0, 2), skew(1, 0));
    // Two-body rate vs the full SGP4 motion: agree to 0.1 % of the orbit rate (~1.1e-3 rad/s)
    EXPECT_LT((omega - f0->omega_OI_O_radps).norm(), 1.2e-6) << omega.transpose() << " vs " << f0->omega_OI_O_radps.transpose();
    EXPECT_NEAR(f0->omega_OI_O_radps.norm(), 2.0 * kPi * 15.2426 / 86400.0, 2e-5);
  }
}

TEST(OrbitFrame, BadInputsAreTypedErrors) {
  const Eigen::Vector3d r(7000e3, 0, 0);
  EXPECT_EQ(orbitFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 7e3, 0), OrbitConvention::Jnanam).error().field, "r_I");
  EXPECT_EQ(orbitFrame(r, Eigen::Vector3d::Zero(), OrbitConvention::Jnanam).error().code, ErrorCode::ZeroVector);
  EXPECT_EQ(orbitFrame(r, Eigen::Vector3d(NAN, 0, 0), OrbitConvention::Pegasus).error().code, ErrorCode::NotFinite);
  EXPECT_EQ(orbitFrame(r, Eigen::Vector3d(5e3, 0, 0), OrbitConvention::Pegasus).error().code, ErrorCode::OutOfRange);
}

}  // namespace
