// The attitude filter's sun measurement model (sun_model.hpp): against the plain unit vector where the
// model reduces to it, its Jacobian against numerical differentiation in the MEKF's error convention,
// the field-of-view cut, and the albedo term.
#include <cmath>

#include <gtest/gtest.h>

#include "adcs/flight/sensor_processing.hpp"
#include "adcs/flight/sun_model.hpp"

using namespace adcs::flight;

namespace {
constexpr double kPi = 3.14159265358979323846;
const Vec3 kR_I_m(6.9e6, 1.0e6, -0.5e6);
}  // namespace

TEST(FlightSunModel, WithoutAlbedoAndA90DegreeFieldOfViewItIsTheRotatedSunVector) {
  // Each axis then has one lit face reading the cosine: the eq. 81 difference is the unit vector itself,
  // and the Jacobian is the MEKF's H = -[h x] of updateVector.
  const Quat q = fromRotationVector(Vec3(0.4, -0.3, 0.7));
  const Vec3 sun_I = Vec3(0.2, 0.9, -0.3).normalized();
  const SunModelPrediction m = predictSunMeasurement(q, sun_I, kR_I_m, 0.0, kPi / 2.0, SunVectorMethod::OppositeFaceDifference);
  ASSERT_TRUE(m.ok);
  const Vec3 expected = rotate(q, sun_I);
  EXPECT_LT((m.sun_B - expected).norm(), 1e-12);
  EXPECT_LT((m.H.block<3, 3>(0, 0) + skew(expected)).cwiseAbs().maxCoeff(), 1e-12);
  const double biasSensitivity = m.H.block<3, 3>(0, 3).cwiseAbs().maxCoeff();
  EXPECT_EQ(biasSensitivity, 0.0) << "no bias sensitivity";
}

TEST(FlightSunModel, JacobianMatchesNumericalDifferentiation) {
  const Vec3 sun_I = Vec3(0.6, -0.2, 0.77).normalized();
  for (const SunVectorMethod method : {SunVectorMethod::OppositeFaceDifference, SunVectorMethod::MaxIntensity}) {
    const Quat q = fromRotationVector(Vec3(-0.2, 0.5, 0.3));
    const SunModelPrediction m = predictSunMeasurement(q, sun_I, kR_I_m, 0.3, 60.0 * kPi / 180.0, method);
    ASSERT_TRUE(m.ok);
    // True attitude = dq(dtheta) (x) q_hat (mekf.hpp): perturb and difference.
    const double eps = 1e-7;
    for (int j = 0; j < 3; ++j) {
      Vec3 d = Vec3::Zero();
      d[j] = eps;
      const SunModelPrediction p =
          predictSunMeasurement(multiply(fromRotationVector(d), q), sun_I, kR_I_m, 0.3, 60.0 * kPi / 180.0, method);
      const Vec3 numeric = (p.sun_B - m.sun_B) / eps;
      EXPECT_LT((numeric - m.H.col(j)).norm(), 1e-5) << "column " << j << " method " << static_cast<int>(method);
    }
  }
}

TEST(FlightSunModel, FacesBeyondTheFieldOfViewReadNothing) {
  // Sun 70 deg off +X towards +Y: +X is beyond the 60 deg cut, so only +Y reads; the predicted direction
  // is +Y, not the true sun vector.
  const double a = 70.0 * kPi / 180.0;
  const Vec3 sun_I(std::cos(a), std::sin(a), 0.0);
  const SunModelPrediction m =
      predictSunMeasurement(Quat::identity(), sun_I, kR_I_m, 0.0, 60.0 * kPi / 180.0, SunVectorMethod::OppositeFaceDifference);
  ASSERT_TRUE(m.ok);
  EXPECT_LT((m.sun_B - Vec3::UnitY()).norm(), 1e-12);
}

TEST(FlightSunModel, AlbedoRatioIsTheLambertianFarFieldFactor) {
  // Sub-solar point under the spacecraft at 700 km: factor x (Re / r)^2.
  const Vec3 r = Vec3(7071200.0, 0.0, 0.0);
  const double expected = 0.3 * std::pow(6371200.0 / 7071200.0, 2);
  EXPECT_NEAR(albedoIrradianceRatio(Vec3::UnitX(), r, 0.3), expected, 1e-15);
  EXPECT_DOUBLE_EQ(albedoIrradianceRatio(-Vec3::UnitX(), r, 0.3), 0.0) << "night side: no albedo";
  // The nadir face (-X here, identity attitude) then reads the albedo on top of the direct sun on +Y.
  const SunModelPrediction m =
      predictSunMeasurement(Quat::identity(), Vec3::UnitY(), Vec3(7071200.0, 0.0, 0.0), 0.3, 60.0 * kPi / 180.0,
                            SunVectorMethod::OppositeFaceDifference);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.sun_B.x(), 0.0, 1e-15) << "the sun is at 90 deg from the sub-satellite point: no albedo";
  const SunModelPrediction lit = predictSunMeasurement(Quat::identity(), Vec3(1.0, 1.0, 0.0).normalized(), r, 0.3,
                                                       60.0 * kPi / 180.0, SunVectorMethod::OppositeFaceDifference);
  ASSERT_TRUE(lit.ok);
  const double c = std::sqrt(0.5);
  const double aEff = albedoIrradianceRatio(Vec3(1.0, 1.0, 0.0).normalized(), r, 0.3);
  // +X sees the sun (cos 45), -X the albedo from nadir (cos 0 = 1): u = (c - aEff, c, 0).
  EXPECT_LT((lit.sun_B - Vec3(c - aEff, c, 0.0).normalized()).norm(), 1e-12);
}
