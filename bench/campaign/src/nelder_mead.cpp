#include "adcs/bench/campaign/nelder_mead.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace adcs::bench::campaign {
namespace {

struct Vertex {
  Point x;
  double f;
  long age;  // insertion order: ties keep the older vertex first (Lagarias et al. ordering rule)
};

Point combine(const Point& a, double wa, const Point& b, double wb) {
  Point r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = wa * a[i] + wb * b[i];
  return r;
}

}  // namespace

NelderMeadResult nelderMead(const BatchObjective& objective, const Point& x0, const NelderMeadOptions& o) {
  const std::size_t n = x0.size();
  NelderMeadResult res;
  const bool bounded = o.lower.size() == n && o.upper.size() == n;
  const auto project = [&](Point p) {
    if (bounded) {
      for (std::size_t i = 0; i < n; ++i) p[i] = std::clamp(p[i], o.lower[i], o.upper[i]);
    }
    return p;
  };
  const auto evaluate = [&](const std::vector<Point>& pts) {
    std::vector<double> f = objective(pts);
    f.resize(pts.size(), HUGE_VAL);
    for (double& v : f) {
      if (std::isnan(v)) v = HUGE_VAL;  // a failed evaluation is the worst possible value
    }
    res.evaluations += static_cast<int>(pts.size());
    return f;
  };
  long age = 0;

  // Initial simplex: x0 and x0 + step_i e_i (or - step_i when that leaves the box).
  std::vector<Point> init{project(x0)};
  for (std::size_t i = 0; i < n; ++i) {
    Point p = init[0];
    double step = o.initialStep.size() == n ? o.initialStep[i] : (p[i] != 0.0 ? 0.05 * std::abs(p[i]) : 0.00025);
    if (bounded && p[i] + step > o.upper[i]) step = -step;
    p[i] += step;
    init.push_back(project(p));
  }
  if (static_cast<int>(init.size()) > o.maxEvaluations) {
    res.x = init[0];
    res.f = HUGE_VAL;
    res.stopReason = "max-evaluations";
    return res;
  }
  std::vector<Vertex> s;
  {
    const auto f = evaluate(init);
    for (std::size_t i = 0; i < init.size(); ++i) s.push_back(Vertex{init[i], f[i], age++});
  }
  const auto order = [&] {
    std::stable_sort(s.begin(), s.end(), [](const Vertex& a, const Vertex& b) {
      return a.f < b.f || (a.f == b.f && a.age < b.age);
    });
  };
  order();
  res.history.push_back({0, res.evaluations, s[0].f, "initial"});

  while (true) {
    // Convergence: function values and vertices close to the best.
    double xSpread = 0.0;
    for (std::size_t k = 1; k <= n; ++k) {
      for (std::size_t i = 0; i < n; ++i) xSpread = std::max(xSpread, std::abs(s[k].x[i] - s[0].x[i]));
    }
    if (s[n].f - s[0].f <= o.fTolerance && xSpread <= o.xTolerance) {
      res.stopReason = "converged";
      break;
    }
    if (res.iterations >= o.maxIterations) {
      res.stopReason = "max-iterations";
      break;
    }
    const int remaining = o.maxEvaluations - res.evaluations;
    if (remaining < (o.speculative ? 4 : 1)) {
      res.stopReason = "max-evaluations";
      break;
    }
    Point c(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) c[i] += s[k].x[i] / static_cast<double>(n);
    }
    const Point& xw = s[n].x;
    const Point xr = project(combine(c, 2.0, xw, -1.0));           // c + (c - xw)
    const Point xe = project(combine(c, 3.0, xw, -2.0));           // c + 2 (c - xw)
    const Point xoc = project(combine(c, 1.5, xw, -0.5));          // c + (c - xw) / 2
    const Point xic = project(combine(c, 0.5, xw, 0.5));           // c - (c - xw) / 2
    double fr = 0, fe = 0, foc = 0, fic = 0;
    bool haveE = false, haveOC = false, haveIC = false;
    if (o.speculative) {
      const auto f = evaluate({xr, xe, xoc, xic});
      fr = f[0];
      fe = f[1];
      foc = f[2];
      fic = f[3];
      haveE = haveOC = haveIC = true;
    } else {
      fr = evaluate({xr})[0];
    }
    const auto lazy = [&](bool& have, double& fv, const Point& p) -> bool {
      if (!have) {
        if (o.maxEvaluations - res.evaluations < 1) return false;
        fv = evaluate({p})[0];
        have = true;
      }
      return true;
    };
    std::string step;
    bool shrink = false;
    if (fr < s[0].f) {
      if (!lazy(haveE, fe, xe)) {
        s[n] = Vertex{xr, fr, age++};
        step = "reflect";
      } else if (fe < fr) {
        s[n] = Vertex{xe, fe, age++};
        step = "expand";
      } else {
        s[n] = Vertex{xr, fr, age++};
        step = "reflect";
      }
    } else if (fr < s[n - 1].f) {
      s[n] = Vertex{xr, fr, age++};
      step = "reflect";
    } else if (fr < s[n].f) {
      if (!lazy(haveOC, foc, xoc)) {
        res.stopReason = "max-evaluations";
        break;
      }
      if (foc <= fr) {
        s[n] = Vertex{xoc, foc, age++};
        step = "contract-outside";
      } else {
        shrink = true;
      }
    } else {
      if (!lazy(haveIC, fic, xic)) {
        res.stopReason = "max-evaluations";
        break;
      }
      if (fic < s[n].f) {
        s[n] = Vertex{xic, fic, age++};
        step = "contract-inside";
      } else {
        shrink = true;
      }
    }
    if (shrink) {
      if (o.maxEvaluations - res.evaluations < static_cast<int>(n)) {
        res.stopReason = "max-evaluations";
        break;
      }
      std::vector<Point> pts;
      for (std::size_t k = 1; k <= n; ++k) pts.push_back(project(combine(s[0].x, 0.5, s[k].x, 0.5)));
      const auto f = evaluate(pts);
      for (std::size_t k = 1; k <= n; ++k) s[k] = Vertex{pts[k - 1], f[k - 1], age++};
      step = "shrink";
    }
    ++res.iterations;
    order();
    res.history.push_back({res.iterations, res.evaluations, s[0].f, step});
  }
  res.x = s[0].x;
  res.f = s[0].f;
  return res;
}

}  // namespace adcs::bench::campaign
