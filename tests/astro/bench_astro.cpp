// Performance of the astro models (targets of issue #3, figures in docs/performance.md):
// SGP4 <= 0.5 us per propagation, IGRF degree 13 <= 2 us, sun + eclipse <= 0.3 us.
#include <benchmark/benchmark.h>

#include <cmath>

#include "adcs/astro/constants.hpp"
#include "adcs/astro/eclipse.hpp"
#include "adcs/astro/gmst.hpp"
#include "adcs/astro/igrf.hpp"
#include "adcs/astro/orbit_frame.hpp"
#include "adcs/astro/sgp4.hpp"
#include "adcs/astro/sun.hpp"
#include "adcs/astro/tle.hpp"

namespace {

using namespace adcs::astro;

// JNANAM SSO TLE (column-aligned, docs/astro.md)
const char* kL1 = "1 69696U 16025E   23183.00000000  .00002000  00000-0  49111-4 0  6963";
const char* kL2 = "2 69696  97.3759 191.5890 0001000   0.0000   0.0000 15.24261762696964";

void BM_Sgp4NearEarth(benchmark::State& state) {
  auto sat = Sgp4::create(*parseTle(kL1, kL2));
  double t = 0.0;
  for (auto _ : state) {
    auto s = sat->propagate(t);
    benchmark::DoNotOptimize(s);
    t += 0.1;
    if (t > 1440.0) t = 0.0;
  }
}
BENCHMARK(BM_Sgp4NearEarth);

void BM_Sgp4DeepSpaceGeo(benchmark::State& state) {
  // 28626, 24 h resonant GEO of the verification set (resonance integration from epoch each call)
  auto sat = Sgp4::create(*parseTle("1 28626U 05008A   06176.46683397 -.00000205  00000-0  10000-3 0  2190",
                                    "2 28626   0.0019 286.9433 0000335  13.7918  55.6504  1.00270176  4891"));
  double t = 0.0;
  for (auto _ : state) {
    auto s = sat->propagate(t);
    benchmark::DoNotOptimize(s);
    t += 1.0;
    if (t > 1440.0) t = 0.0;
  }
}
BENCHMARK(BM_Sgp4DeepSpaceGeo);

void BM_IgrfDegree13Field(benchmark::State& state) {
  auto c = IgrfModel::builtin().coefficientsAt(2026.5, static_cast<int>(state.range(0)));
  double lon = 0.0;
  for (auto _ : state) {
    auto b = c->fieldGeocentricNed(6871.2e3, 1.1, lon);
    benchmark::DoNotOptimize(b);
    lon += 0.001;
  }
}
BENCHMARK(BM_IgrfDegree13Field)->Arg(13)->Arg(8);

void BM_IgrfDegree13WithDateInterpolation(benchmark::State& state) {
  const auto& model = IgrfModel::builtin();
  double lon = 0.0;
  double year = 2026.5;
  for (auto _ : state) {
    auto c = model.coefficientsAt(year);
    auto b = c->fieldGeocentricNed(6871.2e3, 1.1, lon);
    benchmark::DoNotOptimize(b);
    lon += 0.001;
    year += 1e-9;
  }
}
BENCHMARK(BM_IgrfDegree13WithDateInterpolation);

void BM_IgrfDegree13Ecef(benchmark::State& state) {
  auto c = IgrfModel::builtin().coefficientsAt(2026.5);
  Eigen::Vector3d r(4000e3, 3000e3, 4500e3);
  for (auto _ : state) {
    auto b = c->fieldEcef(r);
    benchmark::DoNotOptimize(b);
    r.x() += 1.0;
  }
}
BENCHMARK(BM_IgrfDegree13Ecef);

void BM_SunPlusEclipse(benchmark::State& state) {
  JulianDate jd{2461387.5, 0.5};
  const Eigen::Vector3d r(-6000e3, 3000e3, 1000e3);
  for (auto _ : state) {
    auto s = sunPositionMod(jd);
    auto e = shadowConical(r, s->position_MOD());
    benchmark::DoNotOptimize(e);
    jd.fraction += 1e-6;
  }
}
BENCHMARK(BM_SunPlusEclipse);

void BM_SunPlusEclipsePenumbra(benchmark::State& state) {
  // worst case: the disk-overlap fraction is evaluated in the penumbra
  const JulianDate jd{2461387.5, 0.5};
  auto s = sunPositionMod(jd);
  const Eigen::Vector3d sunHat = s->unit_MOD;
  const Eigen::Vector3d side = sunHat.cross(Eigen::Vector3d::UnitZ()).normalized();
  const double r = 6878e3;
  Eigen::Vector3d pos = r * side;
  // search the penumbra along a great circle through the anti-Sun direction, once
  for (double a = 0.5 * kPi; a < kPi; a += 1e-5) {
    pos = r * (std::cos(a) * sunHat + std::sin(a) * side);
    if (shadowConical(pos, s->position_MOD())->state == ShadowState::Penumbra) break;
  }
  for (auto _ : state) {
    auto sp = sunPositionMod(jd);
    auto e = shadowConical(pos, sp->position_MOD());
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_SunPlusEclipsePenumbra);

void BM_GmstAndOrbitFrame(benchmark::State& state) {
  const Eigen::Vector3d r(6878e3, 1000e3, 200e3);
  Eigen::Vector3d v(-1000.0, 7500.0, 800.0);
  JulianDate jd{2461387.5, 0.5};
  for (auto _ : state) {
    auto g = gmst(jd);
    auto f = orbitFrame(r, v, OrbitConvention::Jnanam);
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(f);
    v.x() += 1e-3;
  }
}
BENCHMARK(BM_GmstAndOrbitFrame);

}  // namespace

BENCHMARK_MAIN();
