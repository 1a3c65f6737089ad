#pragma once
// Nelder-Mead simplex minimiser (Nelder & Mead 1965, in the formulation of Lagarias, Reeds, Wright &
// Wright 1998, SIAM J. Optim. 9(1): reflection 1, expansion 2, contraction 1/2, shrink 1/2, ordering
// ties kept by age), derivative-free, for `adcs-bench tune` (the JNANAM "Gain Tuning" procedure).
//
// Bounds by projection: every trial point is clamped into [lower, upper] before it is evaluated and it
// is the clamped point that enters the simplex. Budget: the total number of objective evaluations
// never exceeds maxEvaluations (a step whose batch would overrun it is not started).
//
// Parallel evaluation: the objective takes a batch of points. In `speculative` mode one iteration sends
// the reflection, expansion, outside and inside contraction points as one batch of 4 (evaluated in
// parallel by the caller) and then decides exactly as the sequential method would, so the sequence of
// simplices is identical to the sequential mode's, at the price of unused evaluations; the initial
// simplex (n + 1 points) and a shrink (n points) are one batch each in both modes.
#include <functional>
#include <string>
#include <vector>

namespace adcs::bench::campaign {

using Point = std::vector<double>;
using BatchObjective = std::function<std::vector<double>(const std::vector<Point>&)>;

struct NelderMeadOptions {
  int maxEvaluations = 200;
  int maxIterations = 100;
  double fTolerance = 1e-8;   // stop when f_worst - f_best <= fTolerance ...
  double xTolerance = 1e-8;   // ... and every vertex is within xTolerance (max norm) of the best
  std::vector<double> initialStep;  // per coordinate; empty: 0.05 x |x0_i| (0.00025 for 0), as MATLAB fminsearch
  std::vector<double> lower;  // empty: unbounded
  std::vector<double> upper;
  bool speculative = false;
};

struct NelderMeadIteration {
  int iteration = 0;
  int evaluations = 0;   // cumulated
  double bestF = 0.0;
  std::string step;      // initial, reflect, expand, contract-outside, contract-inside, shrink
};

struct NelderMeadResult {
  Point x;
  double f = 0.0;
  int evaluations = 0;
  int iterations = 0;
  std::string stopReason;  // converged, max-iterations, max-evaluations
  std::vector<NelderMeadIteration> history;
};

NelderMeadResult nelderMead(const BatchObjective& objective, const Point& x0, const NelderMeadOptions& options);

}  // namespace adcs::bench::campaign
