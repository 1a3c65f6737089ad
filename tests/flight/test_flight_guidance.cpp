// Guidance: JNANAM orbit frame (N-01), off-nadir (ADC-6), ground target (ADC-4/7), sun roll (ADC-8).
#include <gtest/gtest.h>

#include "adcs/astro/frames.hpp"
#include "adcs/astro/orbit_frame.hpp"
#include "adcs/flight/guidance.hpp"

using namespace adcs::flight;

namespace {
EphemerisState circularState() {
  EphemerisState e;
  e.orbitValid = true;
  e.r_I_m = Vec3(6878e3, 0, 0);
  e.v_I_mps = Vec3(0, 0, 7612.0);  // polar: velocity along +Z
  e.gmst_rad = 0.0;
  e.sunValid = true;
  e.sun_I = Vec3(0, 1, 0);
  return e;
}
}  // namespace

TEST(FlightGuidance, JnanamOrbitFrameAxesAndRate) {
  const EphemerisState e = circularState();
  const OrbitFrameState o = jnanamOrbitFrame(e.r_I_m, e.v_I_mps);
  ASSERT_TRUE(o.ok);
  // X nadir, Z along velocity, Y = Z x X (JNANAM "Orbit Frame").
  const Vec3 x = toDcm(o.q_OI).transpose().col(0), y = toDcm(o.q_OI).transpose().col(1), z = toDcm(o.q_OI).transpose().col(2);
  EXPECT_LT((x - Vec3(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((z - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((y - z.cross(x)).norm(), 1e-12);
  EXPECT_NEAR(o.omega_OI_I_radps.norm(), 7612.0 / 6878e3, 1e-12);
  EXPECT_GT(o.omega_OI_I_radps.dot(e.r_I_m.cross(e.v_I_mps)), 0.0);
  // Agrees with astro's orbit frame (independent implementation).
  const auto a = adcs::astro::orbitFrame(e.r_I_m, e.v_I_mps, adcs::astro::OrbitConvention::Jnanam);
  ASSERT_TRUE(a.has_value());
  EXPECT_LT((toDcm(o.q_OI) - a->dcm_OI).norm(), 1e-9);
}

TEST(FlightGuidance, NadirIsOrbitFrameAndOffNadirClamped) {
  Guidance g;
  GuidanceParameters p;
  const EphemerisState e = circularState();
  ProfileCommand c;
  const TargetAttitude n = g.update(c, e, p, 0.1);
  ASSERT_TRUE(n.ok);
  EXPECT_LT(rotationAngle(multiply(n.q_TI, conjugate(jnanamOrbitFrame(e.r_I_m, e.v_I_mps).q_OI))), 1e-12);
  c.profile = Profile::OffNadir;
  c.offNadirRoll_rad = 0.2;
  const TargetAttitude r = g.update(c, e, p, 0.1);
  // Body X (boresight toward nadir) is 0.2 rad off nadir.
  const Vec3 xB_I = toDcm(r.q_TI).transpose().col(0);
  EXPECT_NEAR(std::acos(xB_I.dot(-e.r_I_m.normalized())), 0.2, 1e-9);
  c.offNadirRoll_rad = 0.6;  // > 25 deg: clamped
  const TargetAttitude big = g.update(c, e, p, 0.1);
  EXPECT_NEAR(std::acos(toDcm(big.q_TI).transpose().col(0).dot(-e.r_I_m.normalized())), p.maxOffNadir_rad, 1e-9);
}

// guidance.nadirFrame = Pegasus: the N-01 target is the thesis's orbital frame (sec. 2: x along track,
// z nadir, eq. 2.18), checked against astro's independent implementation of that convention.
TEST(FlightGuidance, PegasusNadirFrameIsXAlongTrackZNadir) {
  Guidance g;
  GuidanceParameters p;
  p.nadirFrame = NadirFrame::Pegasus;
  const EphemerisState e = circularState();
  const TargetAttitude n = g.update(ProfileCommand{}, e, p, 0.1);
  ASSERT_TRUE(n.ok);
  const Mat3 dcm_TI = toDcm(n.q_TI);
  EXPECT_LT((Vec3(dcm_TI.row(0).transpose()) - Vec3(0, 0, 1)).norm(), 1e-12);   // x_B along the velocity
  EXPECT_LT((Vec3(dcm_TI.row(2).transpose()) - Vec3(-1, 0, 0)).norm(), 1e-12);  // z_B nadir
  const auto a = adcs::astro::orbitFrame(e.r_I_m, e.v_I_mps, adcs::astro::OrbitConvention::Pegasus);
  ASSERT_TRUE(a.has_value());
  EXPECT_LT((dcm_TI - a->dcm_OI).norm(), 1e-9);
  // q_OI stays the JNANAM orbit frame (the LQR's model takes the target relative to it).
  EXPECT_LT(rotationAngle(multiply(n.q_OI, conjugate(jnanamOrbitFrame(e.r_I_m, e.v_I_mps).q_OI))), 1e-12);
}

TEST(FlightGuidance, GroundTargetPointsTheCommandedAxis) {
  Guidance g;
  GuidanceParameters p;
  const EphemerisState e = circularState();
  ProfileCommand c;
  c.profile = Profile::GroundTarget;
  c.targetLatitude_rad = 0.05;  // north of the sub-satellite point (lat 0, lon 0 at gmst 0)
  c.targetLongitude_rad = 0.02;
  for (auto axis : {PointingAxis::MinusZ, PointingAxis::PlusY}) {
    c.pointingAxis = axis;
    const TargetAttitude t = g.update(c, e, p, 0.1);
    ASSERT_TRUE(t.ok);
    EXPECT_FALSE(t.fellBackToNadir);
    const auto tgt = adcs::astro::ecefFromGeodetic({c.targetLatitude_rad, c.targetLongitude_rad, 0.0});
    const Vec3 los = (*tgt - e.r_I_m).normalized();  // gmst 0: ECEF = TEME
    const Vec3 a = axis == PointingAxis::MinusZ ? Vec3(0, 0, -1) : Vec3(0, 1, 0);
    EXPECT_LT((rotate(t.q_TI, los) - a).norm(), 1e-9);
  }
  // A target on the far side of the Earth falls back to nadir.
  c.targetLongitude_rad = 3.0;
  EXPECT_TRUE(g.update(c, e, p, 0.1).fellBackToNadir);
}

TEST(FlightGuidance, SunRollBringsPanelTowardSun) {
  Guidance g;
  GuidanceParameters p;  // +Y panel
  EphemerisState e = circularState();
  e.sun_I = Vec3(-0.3, 0.5, 0.2).normalized();
  ProfileCommand c;
  c.profile = Profile::SunRoll;
  const TargetAttitude t = g.update(c, e, p, 0.1);
  ASSERT_TRUE(t.ok);
  const Vec3 s_T = rotate(t.q_TI, e.sun_I);
  // Rolled about Z only: Z_T = Z_O, and the sun has no component along X_T in the X-Y plane beyond
  // what the roll cannot remove, i.e. the panel normal +Y is the direction of the sun's X-Y projection.
  EXPECT_NEAR(s_T.x(), 0.0, 1e-9);
  EXPECT_GT(s_T.y(), 0.0);
  const OrbitFrameState o = jnanamOrbitFrame(e.r_I_m, e.v_I_mps);
  EXPECT_LT((toDcm(t.q_TI).transpose().col(2) - toDcm(o.q_OI).transpose().col(2)).norm(), 1e-9);
}
