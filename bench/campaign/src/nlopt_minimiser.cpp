#include "adcs/bench/campaign/nlopt_minimiser.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <nlopt.hpp>

namespace adcs::bench::campaign {

bool parseTuneOptimizer(const std::string& text, TuneOptimizer& out) {
  if (text == "sbplx") {
    out = TuneOptimizer::NloptSubplex;
  } else if (text == "bobyqa") {
    out = TuneOptimizer::NloptBobyqa;
  } else if (text == "neldermead") {
    out = TuneOptimizer::NloptNelderMead;
  } else if (text == "builtin-nm") {
    out = TuneOptimizer::BuiltinNelderMead;
  } else {
    return false;
  }
  return true;
}

const char* tuneOptimizerName(TuneOptimizer o) {
  switch (o) {
    case TuneOptimizer::NloptSubplex: return "sbplx";
    case TuneOptimizer::NloptBobyqa: return "bobyqa";
    case TuneOptimizer::NloptNelderMead: return "neldermead";
    case TuneOptimizer::BuiltinNelderMead: return "builtin-nm";
  }
  return "?";
}

namespace {
struct Context {
  const BatchObjective* objective;
  NelderMeadResult* result;
};

double evaluate(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* c = static_cast<Context*>(data);
  const Point p(x, x + n);
  const double f = (*c->objective)({p}).at(0);
  NelderMeadResult& r = *c->result;
  ++r.evaluations;
  if (r.evaluations == 1 || f < r.f) {
    r.f = f;
    r.x = p;
  }
  r.history.push_back(NelderMeadIteration{r.evaluations, r.evaluations, r.f, "eval"});
  return f;
}

std::string resultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval-reached";
    case nlopt::FTOL_REACHED: return "ftol-reached";
    case nlopt::XTOL_REACHED: return "xtol-reached";
    case nlopt::MAXEVAL_REACHED: return "max-evaluations";
    case nlopt::MAXTIME_REACHED: return "max-time";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}
}  // namespace

NelderMeadResult minimiseNlopt(const BatchObjective& objective, const Point& x0, TuneOptimizer algorithm,
                               const NelderMeadOptions& o) {
  const nlopt::algorithm algo = algorithm == TuneOptimizer::NloptBobyqa       ? nlopt::LN_BOBYQA
                                : algorithm == TuneOptimizer::NloptNelderMead ? nlopt::LN_NELDERMEAD
                                                                              : nlopt::LN_SBPLX;
  const auto n = static_cast<unsigned>(x0.size());
  NelderMeadResult result;
  result.x = x0;
  result.f = std::numeric_limits<double>::infinity();
  Context ctx{&objective, &result};
  try {
    nlopt::opt opt(algo, n);
    if (!o.lower.empty()) opt.set_lower_bounds(o.lower);
    if (!o.upper.empty()) opt.set_upper_bounds(o.upper);
    opt.set_min_objective(evaluate, &ctx);
    opt.set_maxeval(std::max(1, o.maxEvaluations));
    opt.set_ftol_abs(o.fTolerance);
    opt.set_xtol_abs(std::vector<double>(n, o.xTolerance));
    if (!o.initialStep.empty()) opt.set_initial_step(o.initialStep);
    std::vector<double> x = x0;
    double f = 0.0;
    result.stopReason = resultName(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    result.stopReason = "roundoff-limited";
  } catch (const nlopt::forced_stop&) {
    result.stopReason = "forced-stop";
  } catch (const std::exception& e) {
    result.stopReason = std::string("failure: ") + e.what();
  }
  result.iterations = result.evaluations;
  return result;
}

}  // namespace adcs::bench::campaign
