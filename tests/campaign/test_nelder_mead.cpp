// Nelder-Mead (bench/campaign/nelder_mead.hpp) on functions with known minima.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/bench/campaign/nelder_mead.hpp"

namespace c = adcs::bench::campaign;

namespace {
c::BatchObjective batch(std::function<double(const c::Point&)> f, int* calls = nullptr, std::vector<std::size_t>* sizes = nullptr) {
  return [f, calls, sizes](const std::vector<c::Point>& pts) {
    std::vector<double> out;
    for (const auto& p : pts) out.push_back(f(p));
    if (calls) *calls += static_cast<int>(pts.size());
    if (sizes) sizes->push_back(pts.size());
    return out;
  };
}
double rosenbrock(const c::Point& x) { return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2); }
}  // namespace

TEST(CampaignNelderMead, RosenbrockFromTheClassicStart) {
  c::NelderMeadOptions o;
  o.maxEvaluations = 2000;
  o.maxIterations = 2000;
  o.fTolerance = 1e-12;
  o.xTolerance = 1e-8;
  int calls = 0;
  const auto r = c::nelderMead(batch(rosenbrock, &calls), {-1.2, 1.0}, o);
  EXPECT_EQ(r.stopReason, "converged");
  EXPECT_NEAR(r.x[0], 1.0, 1e-5);
  EXPECT_NEAR(r.x[1], 1.0, 1e-5);
  EXPECT_LT(r.f, 1e-10);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LE(r.evaluations, o.maxEvaluations);
}

TEST(CampaignNelderMead, IllConditionedQuadraticInSixDimensions) {
  const c::Point centre{3.0, -1.0, 0.5, 2.0, -4.0, 1.5};
  const auto f = [&](const c::Point& x) {
    double s = 0;
    for (std::size_t i = 0; i < 6; ++i) s += std::pow(10.0, static_cast<double>(i) / 2.0) * std::pow(x[i] - centre[i], 2);
    return 7.0 + s;
  };
  c::NelderMeadOptions o;
  o.maxEvaluations = 20000;
  o.maxIterations = 20000;
  o.fTolerance = 1e-14;
  o.xTolerance = 1e-9;
  o.initialStep.assign(6, 1.0);
  const auto r = c::nelderMead(batch(f), c::Point(6, 0.0), o);
  EXPECT_EQ(r.stopReason, "converged");
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(r.x[i], centre[i], 1e-5) << i;
  EXPECT_NEAR(r.f, 7.0, 1e-9);
}

TEST(CampaignNelderMead, BoundsByProjectionFindTheConstrainedMinimum) {
  // Minimum of (x - 3)^2 + (y + 2)^2 on [-1, 2] x [-1, 1] is the corner (2, -1).
  c::NelderMeadOptions o;
  o.lower = {-1.0, -1.0};
  o.upper = {2.0, 1.0};
  o.maxEvaluations = 500;
  o.maxIterations = 500;
  o.fTolerance = 1e-12;
  o.xTolerance = 1e-9;
  bool outside = false;
  const auto f = [&](const c::Point& x) {
    if (x[0] < -1.0 || x[0] > 2.0 || x[1] < -1.0 || x[1] > 1.0) outside = true;
    return std::pow(x[0] - 3.0, 2) + std::pow(x[1] + 2.0, 2);
  };
  const auto r = c::nelderMead(batch(f), {0.0, 0.0}, o);
  EXPECT_FALSE(outside) << "a point outside the bounds was evaluated";
  EXPECT_NEAR(r.x[0], 2.0, 1e-7);
  EXPECT_NEAR(r.x[1], -1.0, 1e-7);
  EXPECT_NEAR(r.f, 2.0, 1e-6);
}

TEST(CampaignNelderMead, TheEvaluationBudgetIsNeverExceeded) {
  for (const bool spec : {false, true}) {
    for (int budget : {3, 7, 10, 25, 41}) {
      c::NelderMeadOptions o;
      o.maxEvaluations = budget;
      o.maxIterations = 1000;
      o.speculative = spec;
      int calls = 0;
      const auto r = c::nelderMead(batch(rosenbrock, &calls), {-1.2, 1.0}, o);
      EXPECT_LE(calls, budget) << "speculative " << spec << " budget " << budget;
      EXPECT_EQ(r.evaluations, calls);
      EXPECT_TRUE(r.stopReason == "max-evaluations" || r.stopReason == "converged") << r.stopReason;
    }
  }
}

TEST(CampaignNelderMead, SpeculativeBatchesFollowTheSequentialPath) {
  c::NelderMeadOptions o;
  o.maxEvaluations = 100000;
  o.maxIterations = 60;
  std::vector<std::size_t> sizes;
  const auto seq = c::nelderMead(batch(rosenbrock), {-1.2, 1.0}, o);
  o.speculative = true;
  const auto spec = c::nelderMead(batch(rosenbrock, nullptr, &sizes), {-1.2, 1.0}, o);
  ASSERT_EQ(seq.history.size(), spec.history.size());
  for (std::size_t i = 0; i < seq.history.size(); ++i) {
    EXPECT_EQ(seq.history[i].step, spec.history[i].step) << i;
    EXPECT_EQ(seq.history[i].bestF, spec.history[i].bestF) << i;
  }
  EXPECT_EQ(seq.x, spec.x);
  EXPECT_GT(spec.evaluations, seq.evaluations);
  // Initial simplex n + 1 = 3 points, then batches of 4 (trial points) or 2 (a shrink).
  ASSERT_FALSE(sizes.empty());
  EXPECT_EQ(sizes[0], 3U);
  for (std::size_t i = 1; i < sizes.size(); ++i) EXPECT_TRUE(sizes[i] == 4U || sizes[i] == 2U) << sizes[i];
}

TEST(CampaignNelderMead, FailedEvaluationsAreTheWorstValue) {
  // NaN (a failed simulation) must never become the best vertex.
  const auto f = [](const c::Point& x) { return x[0] < 0.5 ? std::nan("") : std::pow(x[0] - 1.0, 2); };
  c::NelderMeadOptions o;
  o.maxEvaluations = 300;
  o.maxIterations = 300;
  o.fTolerance = 1e-12;
  o.xTolerance = 1e-9;
  o.initialStep = {0.5};
  const auto r = c::nelderMead(batch(f), {2.0}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
}
