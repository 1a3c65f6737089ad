// tune's NLopt optimisers (nlopt_minimiser.hpp) on problems with known minima, through the same
// batch-objective interface tune uses: every evaluation counted, the budget and the bounds honoured.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/bench/campaign/nlopt_minimiser.hpp"

namespace c = adcs::bench::campaign;

namespace {
c::BatchObjective counted(double (*f)(const c::Point&), int& calls, const c::NelderMeadOptions& o, bool& outOfBounds) {
  return [f, &calls, o, &outOfBounds](const std::vector<c::Point>& pts) {
    std::vector<double> v;
    for (const auto& p : pts) {
      ++calls;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[i] < o.lower[i] - 1e-12 || p[i] > o.upper[i] + 1e-12) outOfBounds = true;
      }
      v.push_back(f(p));
    }
    return v;
  };
}
double quadratic6(const c::Point& x) {  // ill-conditioned, minimum 0 at (1, -2, 3, 0.5, -1, 2)
  const double m[6] = {1, -2, 3, 0.5, -1, 2};
  double s = 0.0;
  for (std::size_t i = 0; i < 6; ++i) s += std::pow(10.0, static_cast<double>(i) / 2.0) * (x[i] - m[i]) * (x[i] - m[i]);
  return s;
}
double rosenbrock(const c::Point& x) { return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2); }
double cornerPlane(const c::Point& x) { return x[0] + 2.0 * x[1]; }  // box minimum at the lower corner
}  // namespace

TEST(TuneNlopt, EveryAlgorithmFindsTheSixDimensionalQuadraticMinimum) {
  for (const auto algo : {c::TuneOptimizer::NloptSubplex, c::TuneOptimizer::NloptBobyqa, c::TuneOptimizer::NloptNelderMead}) {
    c::NelderMeadOptions o;
    o.maxEvaluations = 3000;
    o.lower.assign(6, -5.0);
    o.upper.assign(6, 5.0);
    o.initialStep.assign(6, 1.0);
    int calls = 0;
    bool outside = false;
    const auto r = c::minimiseNlopt(counted(quadratic6, calls, o, outside), c::Point(6, 0.0), algo, o);
    EXPECT_LT(r.f, 1e-6) << c::tuneOptimizerName(algo) << " stop " << r.stopReason;
    EXPECT_NEAR(r.x[2], 3.0, 1e-3) << c::tuneOptimizerName(algo);
    EXPECT_EQ(r.evaluations, calls);
    EXPECT_EQ(r.history.size(), static_cast<std::size_t>(calls));
    EXPECT_FALSE(outside) << c::tuneOptimizerName(algo);
    EXPECT_DOUBLE_EQ(quadratic6(r.x), r.f);  // the reported point is the one that scored f
  }
}

TEST(TuneNlopt, BudgetBoundsAndCornerMinimum) {
  for (const auto algo : {c::TuneOptimizer::NloptSubplex, c::TuneOptimizer::NloptBobyqa, c::TuneOptimizer::NloptNelderMead}) {
    c::NelderMeadOptions o;
    o.maxEvaluations = 17;
    o.lower = {-1.5, -0.5};
    o.upper = {2.0, 3.0};
    o.initialStep = {0.5, 0.5};
    int calls = 0;
    bool outside = false;
    const auto r = c::minimiseNlopt(counted(rosenbrock, calls, o, outside), {-1.2, 1.0}, algo, o);
    EXPECT_LE(calls, 17) << c::tuneOptimizerName(algo);
    EXPECT_EQ(r.stopReason, "max-evaluations") << c::tuneOptimizerName(algo);
    EXPECT_LT(r.f, rosenbrock({-1.2, 1.0})) << c::tuneOptimizerName(algo);
    EXPECT_FALSE(outside);

    o.maxEvaluations = 400;
    calls = 0;
    const auto k = c::minimiseNlopt(counted(cornerPlane, calls, o, outside), {1.0, 1.0}, algo, o);
    EXPECT_NEAR(k.x[0], -1.5, 1e-4) << c::tuneOptimizerName(algo);
    EXPECT_NEAR(k.x[1], -0.5, 1e-4) << c::tuneOptimizerName(algo);
    EXPECT_FALSE(outside);
  }
}

TEST(TuneNlopt, NamesRoundTripAndUnknownIsRefused) {
  for (const char* n : {"sbplx", "bobyqa", "neldermead", "builtin-nm"}) {
    c::TuneOptimizer o{};
    ASSERT_TRUE(c::parseTuneOptimizer(n, o)) << n;
    EXPECT_STREQ(c::tuneOptimizerName(o), n);
  }
  c::TuneOptimizer o{};
  EXPECT_FALSE(c::parseTuneOptimizer("fmincon", o));
}
