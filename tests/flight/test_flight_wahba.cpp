// Wahba's problem by SVD (Algorithm 3) and the initial bias of eq. 20-23.
#include <random>

#include <gtest/gtest.h>

#include "adcs/flight/wahba.hpp"

using namespace adcs::flight;

TEST(FlightWahba, ExactRecoveryAndLoss) {
  std::mt19937 g(6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Quat q = normalized(Quat{n(g), n(g), n(g), n(g)});
    const Vec3 r1(n(g), n(g), n(g)), r2(n(g), n(g), n(g));
    const WahbaResult w = solveWahba(rotate(q, r1), r1, 1.0, rotate(q, r2), r2, 1.0);
    ASSERT_TRUE(w.ok);
    EXPECT_LT(rotationAngle(multiply(w.q_BI, conjugate(q))), 1e-9);
    EXPECT_LT(w.loss, 1e-18);
  }
  // Parallel vectors: no solution.
  EXPECT_FALSE(solveWahba(Vec3(1, 0, 0), Vec3(1, 0, 0), 1, Vec3(2, 0, 0), Vec3(2, 0, 0), 1).ok);
}

TEST(FlightWahba, NoisyVectorsGiveBoundedError) {
  std::mt19937 g(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Quat q = fromRotationVector(Vec3(0.5, 1.0, -0.3));
  const Vec3 r1 = Vec3(0.2, 0.9, -0.4).normalized(), r2 = Vec3(-0.7, 0.1, 0.7).normalized();
  double maxErr = 0.0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 b1 = rotate(q, r1) + 0.01 * Vec3(n(g), n(g), n(g));
    const Vec3 b2 = rotate(q, r2) + 0.01 * Vec3(n(g), n(g), n(g));
    const WahbaResult w = solveWahba(b1, r1, 1.0, b2, r2, 1.0);
    maxErr = std::max(maxErr, rotationAngle(multiply(w.q_BI, conjugate(q))));
  }
  EXPECT_LT(maxErr, 0.06);  // ~5 sigma of 0.01 rad per vector
}

TEST(FlightWahba, InitialBiasEq20To23) {
  // Truth: constant body rate; gyro = rate + bias (eq. 72); Wahba solutions from exact vectors.
  const Vec3 w(0.01, -0.02, 0.015), beta(0.03, -0.01, 0.02);
  const Vec3 r1 = Vec3(0.2, 0.9, -0.4).normalized(), r2 = Vec3(-0.7, 0.1, 0.7).normalized();
  Quat q = fromRotationVector(Vec3(0.3, 0.2, 0.1));
  InitialBiasEstimator e;
  const double dt = 0.1;
  for (int k = 0; k < 200 && !e.done(5); ++k) {
    if (e.wantsSolution(2.0)) {
      const WahbaResult s = solveWahba(rotate(q, r1), r1, 1, rotate(q, r2), r2, 1);
      e.addSolution(s.q_BI);
    }
    e.addGyro(w + beta, dt);
    q = propagate(q, w, dt);
  }
  ASSERT_TRUE(e.done(5));
  EXPECT_LT((e.meanRate() - w).norm(), 1e-9);
  EXPECT_LT((e.bias() - beta).norm(), 1e-9);
}
