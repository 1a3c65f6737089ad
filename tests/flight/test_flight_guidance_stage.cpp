// Pipeline stage "guidance" (guidance_stage.hpp): the OBC's profile is held until replaced (a change
// is reported, for the LQR), the error of the estimate relative to the target (eq. 34 and eq. 30's
// omega_BT), none without an estimate.
#include <gtest/gtest.h>

#include "adcs/flight/control.hpp"
#include "adcs/flight/guidance_stage.hpp"

using namespace adcs::flight;

namespace {
EphemerisState orbitState() {
  EphemerisState eph;
  eph.orbitValid = true;
  eph.r_I_m = Vec3(7.0e6, 0.0, 0.0);
  eph.v_I_mps = Vec3(0.0, 7.546e3, 0.0);
  return eph;
}
}  // namespace

TEST(FlightGuidanceStage, ProfileCommandsAreHeldAndChangesReported) {
  GuidanceStage g;
  ObcCommands none;
  EXPECT_FALSE(g.command(none));
  ObcCommands roll;
  roll.profileValid = true;
  roll.profile.profile = Profile::SunRoll;
  EXPECT_TRUE(g.command(roll));
  EXPECT_FALSE(g.command(roll)) << "the same profile again: no change";
  EXPECT_FALSE(g.command(none));
  const PointingTarget t = g.update(orbitState(), AttitudeEstimate{}, 0.1, GuidanceParameters{});
  EXPECT_EQ(t.profile, Profile::SunRoll) << "held";
  g.reset();
  EXPECT_EQ(g.update(orbitState(), AttitudeEstimate{}, 0.1, GuidanceParameters{}).profile, Profile::Nadir);
}

TEST(FlightGuidanceStage, ErrorOfTheEstimateRelativeToTheTarget) {
  GuidanceStage g;
  const GuidanceParameters p;
  AttitudeEstimate none;
  const PointingTarget t0 = g.update(orbitState(), none, 0.1, p);
  ASSERT_TRUE(t0.target.ok);
  EXPECT_DOUBLE_EQ(t0.attitudeError_rad, 0.0) << "no estimate: no error";
  AttitudeEstimate e;
  e.initialised = true;
  const Quat off = fromRotationVector(Vec3(0.0, 0.1, 0.0));
  e.q_BI = multiply(off, t0.target.q_TI);  // body 0.1 rad from the target
  e.omega_BI_B_radps = rotate(e.q_BI, t0.target.omega_TI_I_radps) + Vec3(0.001, 0.0, 0.0);
  const PointingTarget t = g.update(orbitState(), e, 0.1, p);
  EXPECT_NEAR(t.attitudeError_rad, 0.1, 1e-9);
  EXPECT_LT(rotationAngle(multiply(t.q_BT, conjugate(off))), 1e-9) << "q_BT = q_BI (x) conj(q_TI)";
  EXPECT_LT((t.omega_BT_B_radps - Vec3(0.001, 0.0, 0.0)).norm(), 1e-12);
}
