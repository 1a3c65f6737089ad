#pragma once
// The optimisers of `adcs-bench tune` from NLopt (issue 16; Debian libnlopt-cxx-dev, Johnson, "The NLopt
// nonlinear-optimization package"): bounded, derivative-free local methods
//   neldermead  NLOPT_LN_NELDERMEAD (Nelder & Mead 1965, with NLopt's bound handling)
//   sbplx       NLOPT_LN_SBPLX      (Rowan's Subplex: Nelder-Mead on subspaces, more robust on noisy f)
//   bobyqa      NLOPT_LN_BOBYQA     (Powell 2009: a quadratic model from 2n + 1 points in a trust region)
// and, for the comparison recorded in docs/bench.md "tune", the project's own Nelder-Mead (nelder_mead.hpp)
// as `builtin-nm`. NLopt asks for one point at a time: a batch of the tune objective is one evaluation.
#include <string>
#include <vector>

#include "adcs/bench/campaign/nelder_mead.hpp"

namespace adcs::bench::campaign {

enum class TuneOptimizer { NloptSubplex, NloptBobyqa, NloptNelderMead, BuiltinNelderMead };

bool parseTuneOptimizer(const std::string& text, TuneOptimizer& out);
const char* tuneOptimizerName(TuneOptimizer o);

// Minimises objective (called with batches of one point) from x0 within options.lower/upper (required
// by BOBYQA; all three honour them). Of the Nelder-Mead options it uses maxEvaluations (NLopt maxeval),
// fTolerance (ftol_abs), xTolerance (xtol_abs, every coordinate) and initialStep. The result's
// history has one entry per evaluation (step "eval"); stopReason is NLopt's result code in words
// (ftol-reached, xtol-reached, max-evaluations, roundoff-limited, failure: ...).
NelderMeadResult minimiseNlopt(const BatchObjective& objective, const Point& x0, TuneOptimizer algorithm,
                               const NelderMeadOptions& options);

}  // namespace adcs::bench::campaign
