#include "adcs/bench/tools/error_metric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

namespace adcs::bench::tools {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Window {
  double start_s;
  double end_s;
};

// The complete windows of length o.window_s from o.start_s that end by min(o.end_s, last sample + h/2).
// A sample at t belongs to [start, end) of its window.
std::vector<Window> completeWindows(const std::vector<ErrorSample>& s, const WindowOptions& o) {
  std::vector<Window> w;
  if (s.empty() || !(o.window_s > 0.0)) return w;
  const double h = sampleSpacing(s);
  // The last sample stands for the interval [t_last, t_last + h): a window ending there is complete.
  const double dataEnd = s.back().t_s + h;
  // o.end_s is the time of the last sample evaluated, which also stands for the interval after it.
  const double end = std::min(o.end_s + h, dataEnd);
  for (std::size_t k = 0;; ++k) {
    const double a = o.start_s + static_cast<double>(k) * o.window_s;
    const double b = a + o.window_s;
    if (b > end + 1e-9 * o.window_s) break;
    w.push_back({a, b});
  }
  return w;
}

// Window index of a time, or -1.
std::ptrdiff_t windowIndex(double t, const WindowOptions& o, std::size_t count) {
  if (t < o.start_s) return -1;
  const double k = std::floor((t - o.start_s) / o.window_s + 1e-12);
  if (k < 0.0 || k >= static_cast<double>(count)) return -1;
  return static_cast<std::ptrdiff_t>(k);
}

struct WindowAccum {
  std::size_t all = 0;
  std::size_t sunlit = 0;
  std::array<std::size_t, 3> n{};      // per class
  std::array<Components, 3> sum{};     // per class
};

std::vector<WindowAccum> accumulate(const std::vector<ErrorSample>& s, const std::vector<Window>& w,
                                    const WindowOptions& o) {
  std::vector<WindowAccum> acc(w.size());
  for (const auto& x : s) {
    const auto k = windowIndex(x.t_s, o, w.size());
    if (k < 0) continue;
    auto& a = acc[static_cast<std::size_t>(k)];
    ++a.all;
    if (x.sunlit) ++a.sunlit;
    const Components c = componentsDeg(x.e_rad);
    for (int cls = 0; cls < 3; ++cls) {
      if (!inClass(static_cast<Illumination>(cls), x.sunlit)) continue;
      const auto ci = static_cast<std::size_t>(cls);
      ++a.n[ci];
      for (std::size_t i = 0; i < 4; ++i) a.sum[ci][i] += c[i];
    }
  }
  return acc;
}

std::vector<std::optional<WindowValue>> classWindows(const std::vector<ErrorSample>& s, Illumination c,
                                                     const WindowOptions& o) {
  const auto w = completeWindows(s, o);
  const auto acc = accumulate(s, w, o);
  const double h = sampleSpacing(s);
  const double expected = h > 0.0 ? o.window_s / h : 1.0;
  const auto ci = static_cast<std::size_t>(c);
  std::vector<std::optional<WindowValue>> out(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const auto& a = acc[k];
    if (a.n[ci] == 0 || static_cast<double>(a.n[ci]) < o.minCoverage * expected - 1e-9) continue;
    WindowValue v;
    v.start_s = w[k].start_s;
    v.end_s = w[k].end_s;
    v.samples = a.n[ci];
    v.sunlitFraction = static_cast<double>(a.sunlit) / static_cast<double>(a.all);
    // Rectangle rule on a uniformly sampled series: (1/dt) * integral = the sample mean.
    for (std::size_t i = 0; i < 4; ++i) v.mean_deg[i] = a.sum[ci][i] / static_cast<double>(a.n[ci]);
    out[k] = v;
  }
  return out;
}
}  // namespace

bool inClass(Illumination c, bool sunlit) {
  switch (c) {
    case Illumination::All: return true;
    case Illumination::Sunlit: return sunlit;
    case Illumination::Eclipse: return !sunlit;
  }
  return false;
}

Components componentsDeg(const Vec3& e) {
  const double angle = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  return {angle * kRadToDeg, e[0] * kRadToDeg, e[1] * kRadToDeg, e[2] * kRadToDeg};
}

double sampleSpacing(const std::vector<ErrorSample>& s) {
  if (s.size() < 2) return 0.0;
  std::vector<double> d;
  d.reserve(s.size() - 1);
  for (std::size_t i = 1; i < s.size(); ++i) d.push_back(s[i].t_s - s[i - 1].t_s);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

std::vector<WindowValue> windowMeans(const std::vector<ErrorSample>& s, Illumination c, const WindowOptions& o) {
  std::vector<WindowValue> out;
  for (const auto& v : classWindows(s, c, o)) {
    if (v) out.push_back(*v);
  }
  return out;
}

std::vector<RelativeSample> relativeErrors(const std::vector<ErrorSample>& s, const WindowOptions& o) {
  const auto w = classWindows(s, Illumination::All, o);
  std::vector<RelativeSample> out;
  for (const auto& x : s) {
    const auto k = windowIndex(x.t_s, o, w.size());
    if (k < 0 || !w[static_cast<std::size_t>(k)]) continue;
    const auto& m = w[static_cast<std::size_t>(k)]->mean_deg;
    const Components c = componentsDeg(x.e_rad);
    RelativeSample r;
    r.t_s = x.t_s;
    r.sunlit = x.sunlit;
    for (std::size_t i = 0; i < 4; ++i) r.rel_deg[i] = c[i] - m[i];
    out.push_back(r);
  }
  return out;
}

std::vector<DriftValue> driftErrors(const std::vector<ErrorSample>& s, Illumination c, const WindowOptions& o) {
  const auto w = classWindows(s, c, o);
  std::vector<DriftValue> out;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    if (!w[k] || !w[k + 1]) continue;
    DriftValue d;
    d.start_s = w[k]->start_s;
    d.end_s = w[k + 1]->end_s;
    for (std::size_t i = 0; i < 4; ++i) d.drift_deg[i] = w[k + 1]->mean_deg[i] - w[k]->mean_deg[i];
    out.push_back(d);
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return v[lo] * (1.0 - f) + v[hi] * f;
}

Stats describe(const std::vector<double>& x, const BootstrapOptions& b) {
  Stats st;
  st.n = x.size();
  if (x.empty()) return st;
  std::vector<double> a(x.size());
  double sum = 0.0;
  double sumSq = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    a[i] = std::abs(x[i]);
    sum += a[i];
    sumSq += x[i] * x[i];
    st.maxAbs = std::max(st.maxAbs, a[i]);
  }
  const double n = static_cast<double>(x.size());
  st.meanAbs = sum / n;
  st.rms = std::sqrt(sumSq / n);
  st.p95Abs = percentile(a, 0.95);

  // Circular moving-block bootstrap (Politis & Romano 1992 without random block lengths): ceil(n/L) blocks
  // of L consecutive samples from uniform random starts, wrapped at the end, truncated to n samples.
  const std::size_t len = std::clamp<std::size_t>(b.blockLength, 1, x.size());
  std::mt19937_64 rng(b.seed);
  std::vector<double> means;
  means.reserve(b.resamples);
  for (std::size_t r = 0; r < b.resamples; ++r) {
    double s = 0.0;
    std::size_t taken = 0;
    while (taken < x.size()) {
      // Modulo of a 64-bit draw: the bias is < n / 2^64, and unlike std::uniform_int_distribution the result
      // does not depend on the standard library.
      const std::size_t start = static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(x.size()));
      for (std::size_t j = 0; j < len && taken < x.size(); ++j, ++taken) s += a[(start + j) % x.size()];
    }
    means.push_back(s / n);
  }
  if (means.empty()) {
    st.ciLow = st.ciHigh = st.meanAbs;
  } else {
    const double alpha = 1.0 - b.confidence;
    st.ciLow = percentile(means, alpha / 2.0);
    st.ciHigh = percentile(means, 1.0 - alpha / 2.0);
  }
  return st;
}

}  // namespace adcs::bench::tools
