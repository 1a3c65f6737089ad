#pragma once
// The pointing-error metrics of the JNANAM design document, section "Error Metric / Pointing Error",
// computed from error time series (pure functions, no I/O):
//   AKE / APE  absolute knowledge / performance error: the instantaneous e_k(t), e_p(t)
//   MKE / MPE  mean over consecutive windows of dt = 500 s, eqs. (13), (14)
//   RKE / RPE  e(t) minus the mean of the window containing t, dt = 500 s, eqs. (15), (16)
//   DPE        difference of the means of two windows of one observation period, dt1 = dt2 = 250 s
//              ("For SSO the time periods were selected as dt1 = dt2 = 250 sec"), eq. (17)
// "Confidence intervals were calculated by the bootstrap method": a seeded, reproducible bootstrap of the
// mean |error| (moving-block for the instantaneous series, whose samples are autocorrelated).
//
// An error sample is the rotation vector of the error quaternion (q_true * conj(q_ref) for e_p,
// q_true * conj(q_est) for e_k, as adcs/bench/metrics.hpp), components in B. Each metric is given for
// four components: "angle" (the total rotation angle |e|) and the signed axes x, y, z (ECSS-E-ST-60-10C
// sense, which the document's definitions follow: MPE per axis is the signed bias, RPE the signed
// deviation from it); statistics are over the absolute values. Choices are in docs/bench.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace adcs::bench::tools {

using Vec3 = std::array<double, 3>;
// [0] = total angle, [1..3] = x, y, z; degrees.
using Components = std::array<double, 4>;
inline constexpr std::array<std::string_view, 4> kComponentNames{"angle", "x", "y", "z"};

struct ErrorSample {
  double t_s = 0.0;
  Vec3 e_rad{};       // rotation vector of the error quaternion, body axes
  bool sunlit = true;
};

enum class Illumination { All = 0, Sunlit = 1, Eclipse = 2 };
inline constexpr std::array<std::string_view, 3> kIlluminationNames{"all", "sunlit", "eclipse"};
bool inClass(Illumination c, bool sunlit);

// Instantaneous components of one sample (deg): angle = |e|, then the signed axes.
Components componentsDeg(const Vec3& e_rad);

// One window of a windowed metric.
struct WindowValue {
  double start_s = 0.0;
  double end_s = 0.0;
  std::size_t samples = 0;        // samples of the class inside the window
  double sunlitFraction = 0.0;    // of all samples inside the window
  Components mean_deg{};          // time mean of the class's samples (uniform sampling: the sample mean)
};

struct WindowOptions {
  double window_s = 500.0;        // JNANAM "Mean Knowledge Error": dt = 500 s
  double start_s = 0.0;           // first window starts here
  double end_s = 1e300;           // windows must end by here (a trailing partial window is dropped)
  double minCoverage = 0.5;       // a window counts for a class when the class fills >= this fraction of it
};

// Nominal sample spacing of a series (median of the time differences); 0 for fewer than two samples.
double sampleSpacing(const std::vector<ErrorSample>& s);

// Consecutive windows [start + k dt, start + (k+1) dt) with the mean of the class's samples, eq. (13)/(14).
std::vector<WindowValue> windowMeans(const std::vector<ErrorSample>& s, Illumination c, const WindowOptions& o);

// Relative error, eq. (15)/(16): e(t) minus the all-sample mean of the window containing t; samples outside
// every complete window are dropped. The result keeps each sample's own illumination.
struct RelativeSample {
  double t_s = 0.0;
  bool sunlit = true;
  Components rel_deg{};
};
std::vector<RelativeSample> relativeErrors(const std::vector<ErrorSample>& s, const WindowOptions& o);

// Drift error, eq. (17): DPE_j = mean(window j+1) - mean(window j) for adjacent windows both valid for the
// class (dt1 = dt2 = o.window_s, 250 s for the SSO of the document).
struct DriftValue {
  double start_s = 0.0;  // start of the first window of the pair
  double end_s = 0.0;    // end of the second
  Components drift_deg{};
};
std::vector<DriftValue> driftErrors(const std::vector<ErrorSample>& s, Illumination c, const WindowOptions& o);

struct BootstrapOptions {
  std::size_t resamples = 1000;
  std::uint64_t seed = 1;
  std::size_t blockLength = 1;    // samples per block (1 = ordinary iid bootstrap)
  double confidence = 0.95;
};

struct Stats {
  std::size_t n = 0;
  double meanAbs = 0.0;
  double ciLow = 0.0;   // bootstrap percentile interval of meanAbs
  double ciHigh = 0.0;
  double p95Abs = 0.0;
  double maxAbs = 0.0;
  double rms = 0.0;
};

// Statistics of |x|; the interval is a circular moving-block bootstrap of the mean (std::mt19937_64,
// which the C++ standard pins, so the same seed gives the same interval on every platform).
Stats describe(const std::vector<double>& x, const BootstrapOptions& b);

// Linear-interpolated percentile (p in 0..1) of v.
double percentile(std::vector<double> v, double p);

}  // namespace adcs::bench::tools
