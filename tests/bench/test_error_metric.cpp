// JNANAM "Error Metric" computations on synthetic error series whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "adcs/bench/tools/error_metric.hpp"

namespace t = adcs::bench::tools;
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// 1 Hz series over [0, n) s with e_x(t) = f(t) deg, e_y = e_z = 0, illumination by `sunlit(t)`.
template <typename F, typename S>
std::vector<t::ErrorSample> series(int n, F f, S sunlit) {
  std::vector<t::ErrorSample> s;
  for (int i = 0; i < n; ++i) {
    const double ts = static_cast<double>(i);
    s.push_back({ts, {f(ts) * kDeg, 0.0, 0.0}, sunlit(ts)});
  }
  return s;
}
auto always = [](double) { return true; };
}  // namespace

TEST(BenchErrorMetric, ComponentsAreAngleThenSignedAxesInDegrees) {
  const auto c = t::componentsDeg({0.01, -0.02, 0.02});
  EXPECT_NEAR(c[0], 0.03 / kDeg, 1e-12);  // |(0.01, -0.02, 0.02)| = 0.03 rad
  EXPECT_NEAR(c[1], 0.01 / kDeg, 1e-12);
  EXPECT_NEAR(c[2], -0.02 / kDeg, 1e-12);
  EXPECT_NEAR(c[3], 0.02 / kDeg, 1e-12);
}

TEST(BenchErrorMetric, MeanOverConsecutive500sWindowsOfAStepSeries) {
  // eq. (13)/(14): the window means of a series constant on each 500 s window are those constants.
  const double level[] = {1.0, -2.0, 4.0, 0.5};
  const auto s = series(2000, [&](double ts) { return level[static_cast<int>(ts) / 500]; }, always);
  const auto w = t::windowMeans(s, t::Illumination::All, {500.0, 0.0, 1e300, 0.5});
  ASSERT_EQ(w.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(w[k].start_s, 500.0 * static_cast<double>(k));
    EXPECT_DOUBLE_EQ(w[k].end_s, 500.0 * static_cast<double>(k + 1));
    EXPECT_EQ(w[k].samples, 500u);
    EXPECT_NEAR(w[k].mean_deg[1], level[k], 1e-12);              // signed x
    EXPECT_NEAR(w[k].mean_deg[0], std::abs(level[k]), 1e-12);    // angle
  }
}

TEST(BenchErrorMetric, SinusoidWindowMeanIsZeroAndItsAngleMeanIsTwoOverPi) {
  // 100 s period, 5 full periods per window: the sampled mean of sin is 0 exactly; mean |sin| -> 2/pi.
  const auto s = series(1000, [](double ts) { return 3.0 * std::sin(2.0 * std::numbers::pi * ts / 100.0); }, always);
  const auto w = t::windowMeans(s, t::Illumination::All, {500.0, 0.0, 1e300, 0.5});
  ASSERT_EQ(w.size(), 2u);
  for (const auto& v : w) {
    EXPECT_NEAR(v.mean_deg[1], 0.0, 1e-9);
    EXPECT_NEAR(v.mean_deg[0], 3.0 * 2.0 / std::numbers::pi, 3.0 * 1e-3);
  }
}

TEST(BenchErrorMetric, TrailingPartialWindowIsDroppedAndWindowsStartAtTheEvaluationStart) {
  const auto s = series(1300, [](double) { return 1.0; }, always);
  EXPECT_EQ(t::windowMeans(s, t::Illumination::All, {500.0, 0.0, 1e300, 0.5}).size(), 2u);
  const auto w = t::windowMeans(s, t::Illumination::All, {500.0, 200.0, 1e300, 0.5});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0].start_s, 200.0);
  EXPECT_DOUBLE_EQ(w[1].end_s, 1200.0);
  EXPECT_EQ(t::windowMeans(s, t::Illumination::All, {500.0, 0.0, 900.0, 0.5}).size(), 1u);
}

TEST(BenchErrorMetric, SunlitAndEclipseWindowsUseTheirOwnSamples) {
  // Sunlit 1 deg for t < 1000 s, eclipse 3 deg after; windows from 250 s: [750, 1250) is half and half.
  const auto s = series(2000, [](double ts) { return ts < 1000.0 ? 1.0 : 3.0; }, [](double ts) { return ts < 1000.0; });
  const t::WindowOptions o{500.0, 250.0, 1e300, 0.5};
  const auto all = t::windowMeans(s, t::Illumination::All, o);
  const auto sun = t::windowMeans(s, t::Illumination::Sunlit, o);
  const auto ecl = t::windowMeans(s, t::Illumination::Eclipse, o);
  ASSERT_EQ(all.size(), 3u);  // [250,750) [750,1250) [1250,1750)
  EXPECT_NEAR(all[1].mean_deg[1], 2.0, 1e-12);
  EXPECT_NEAR(all[1].sunlitFraction, 0.5, 1e-12);
  ASSERT_EQ(sun.size(), 2u);
  EXPECT_NEAR(sun[0].mean_deg[1], 1.0, 1e-12);
  EXPECT_NEAR(sun[1].mean_deg[1], 1.0, 1e-12);
  EXPECT_EQ(sun[1].samples, 250u);
  ASSERT_EQ(ecl.size(), 2u);
  EXPECT_NEAR(ecl[0].mean_deg[1], 3.0, 1e-12);
  // Coverage below 50 %: a window with 40 % of one class does not count for it.
  const auto s2 = series(500, [](double) { return 1.0; }, [](double ts) { return ts < 200.0; });
  EXPECT_TRUE(t::windowMeans(s2, t::Illumination::Sunlit, {500.0, 0.0, 1e300, 0.5}).empty());
  EXPECT_EQ(t::windowMeans(s2, t::Illumination::Eclipse, {500.0, 0.0, 1e300, 0.5}).size(), 1u);
}

TEST(BenchErrorMetric, RelativeErrorIsTheDeviationFromItsWindowMean) {
  // eq. (15)/(16): e = level_k + 0.5 sin(2 pi t / 50) -> RPE_x = 0.5 sin(...) exactly.
  const double level[] = {2.0, -1.0, 0.5};  // [1000, 1100) reads the third (ASan: it was past the end)
  auto f = [&](double ts) { return level[static_cast<int>(ts) / 500] + 0.5 * std::sin(2.0 * std::numbers::pi * ts / 50.0); };
  const auto s = series(1100, f, always);
  const auto r = t::relativeErrors(s, {500.0, 0.0, 1e300, 0.5});
  ASSERT_EQ(r.size(), 1000u);  // the samples of [1000, 1100) are in no complete window
  for (const auto& x : r) EXPECT_NEAR(x.rel_deg[1], 0.5 * std::sin(2.0 * std::numbers::pi * x.t_s / 50.0), 1e-9);
}

TEST(BenchErrorMetric, DriftOfALinearTrendIsSlopeTimesWindow) {
  // eq. (17), dt1 = dt2 = 250 s: e_x = 0.002 deg/s * t -> DPE_x = 0.5 deg for every adjacent pair.
  const auto s = series(1000, [](double ts) { return 0.002 * ts; }, always);
  const auto d = t::driftErrors(s, t::Illumination::All, {250.0, 0.0, 1e300, 0.5});
  ASSERT_EQ(d.size(), 3u);
  for (const auto& v : d) {
    EXPECT_NEAR(v.drift_deg[1], 0.5, 1e-9);
    EXPECT_NEAR(v.end_s - v.start_s, 500.0, 1e-12);
  }
}

TEST(BenchErrorMetric, DescribeConstantSeriesHasADegenerateInterval) {
  const auto st = t::describe(std::vector<double>(100, -2.5), {500, 3, 1, 0.95});
  EXPECT_EQ(st.n, 100u);
  EXPECT_DOUBLE_EQ(st.meanAbs, 2.5);
  EXPECT_DOUBLE_EQ(st.ciLow, 2.5);
  EXPECT_DOUBLE_EQ(st.ciHigh, 2.5);
  EXPECT_DOUBLE_EQ(st.maxAbs, 2.5);
  EXPECT_DOUBLE_EQ(st.rms, 2.5);
}

TEST(BenchErrorMetric, PercentileAndMaxOfOneToHundred) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(static_cast<double>(i));
  const auto st = t::describe(v, {10, 1, 1, 0.95});
  EXPECT_NEAR(st.p95Abs, 95.05, 1e-12);  // linear interpolation at 0.95 * 99 = 94.05
  EXPECT_DOUBLE_EQ(st.maxAbs, 100.0);
  EXPECT_NEAR(st.meanAbs, 50.5, 1e-12);
  EXPECT_NEAR(st.rms, std::sqrt(101.0 * 201.0 / 6.0), 1e-9);  // sqrt(sum i^2 / 100)
}

TEST(BenchErrorMetric, BootstrapIntervalOfIidNormalMatchesTheStandardError) {
  std::mt19937_64 g(42);
  std::normal_distribution<double> nd(5.0, 1.0);
  std::vector<double> x(10000);
  for (double& v : x) v = nd(g);
  const auto st = t::describe(x, {2000, 11, 1, 0.95});
  const double se = 1.0 / std::sqrt(10000.0);
  EXPECT_LT(st.ciLow, st.meanAbs);
  EXPECT_GT(st.ciHigh, st.meanAbs);
  EXPECT_NEAR(st.ciHigh - st.ciLow, 2.0 * 1.959964 * se, 0.15 * 2.0 * 1.959964 * se);
  EXPECT_NEAR(0.5 * (st.ciHigh + st.ciLow), st.meanAbs, 0.2 * se);
}

TEST(BenchErrorMetric, BootstrapIsReproducibleFromItsSeed) {
  std::vector<double> x;
  for (int i = 0; i < 500; ++i) x.push_back(std::sin(0.37 * i) + 0.01 * i);
  const auto a = t::describe(x, {300, 7, 5, 0.95});
  const auto b = t::describe(x, {300, 7, 5, 0.95});
  const auto c = t::describe(x, {300, 8, 5, 0.95});
  EXPECT_EQ(a.ciLow, b.ciLow);
  EXPECT_EQ(a.ciHigh, b.ciHigh);
  EXPECT_TRUE(a.ciLow != c.ciLow || a.ciHigh != c.ciHigh);
}

TEST(BenchErrorMetric, BlockBootstrapWidensTheIntervalOfAnAutocorrelatedSeries) {
  // A slowly varying series (period 400 samples): the iid bootstrap treats 4000 samples as independent and
  // is far too narrow; blocks of 100 samples keep the correlation and give a wider interval.
  std::mt19937_64 g(5);
  std::normal_distribution<double> nd(0.0, 0.1);
  std::vector<double> x;
  for (int i = 0; i < 4000; ++i) x.push_back(2.0 + std::sin(2.0 * std::numbers::pi * i / 400.0) + nd(g));
  const auto iid = t::describe(x, {1000, 3, 1, 0.95});
  const auto blk = t::describe(x, {1000, 3, 100, 0.95});
  EXPECT_GT(blk.ciHigh - blk.ciLow, 3.0 * (iid.ciHigh - iid.ciLow));
}

TEST(BenchErrorMetric, EmptyInputsGiveEmptyResults) {
  EXPECT_EQ(t::describe({}, {}).n, 0u);
  EXPECT_TRUE(t::windowMeans({}, t::Illumination::All, {}).empty());
  EXPECT_TRUE(t::relativeErrors({}, {}).empty());
  EXPECT_TRUE(t::driftErrors({}, t::Illumination::All, {}).empty());
  EXPECT_DOUBLE_EQ(t::sampleSpacing({}), 0.0);
}
