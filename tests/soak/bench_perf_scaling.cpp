// bench_perf_scaling: how the plant's cost scales (issue 8, "The performance record": plant cost against
// dynamics step and IGRF degree). The figures go into docs/performance.md through scripts/perf-record.sh.
//  - BM_PlantPeriodVsStep/STEP_MS: one 100 ms control period of the JNANAM plant, every model on, with
//    [integration] step_ms = STEP_MS (RK4 substeps per period = 100 / STEP_MS; docs/plant.md).
//  - BM_IgrfFieldVsDegree/N: one IGRF-14 field evaluation truncated to degree N (the plant evaluates
//    degree 13 once per period, docs/plant.md; the flight software's degree is a parameter).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "adcs/astro/igrf.hpp"
#include "adcs/plant/config_loader.hpp"
#include "adcs/plant/plant.hpp"

namespace {

void BM_PlantPeriodVsStep(benchmark::State& state) {
  const std::string text = "[spacecraft]\nname = \"jnanam\"\n[initial]\nomega_BI_B_dps = [3.0, -2.0, 1.0]\n"
                           "[integration]\nstep_ms = " + std::to_string(state.range(0)) + "\n";
  auto t = adcs::plant::parseToml(text, "bench_perf_scaling");
  if (!t) {
    state.SkipWithError("toml");
    return;
  }
  auto c = adcs::plant::loadPlantScenario(*t);
  if (!c) {
    state.SkipWithError(c.error().message().c_str());
    return;
  }
  auto plant = adcs::plant::Plant::create(*c);
  if (!plant) {
    state.SkipWithError(plant.error().message().c_str());
    return;
  }
  adcs::plant::MtqCommand cmd;
  cmd.enableMask = 0x7;
  int k = 0;
  for (auto _ : state) {
    cmd.duty = {0.5 * std::sin(0.01 * k), -0.3, 0.2 * std::cos(0.02 * k)};
    plant->advance(cmd);
    benchmark::DoNotOptimize(plant->sensors().gyroscope.raw);
    ++k;
  }
  state.counters["substeps"] = static_cast<double>(100 / state.range(0));
}
BENCHMARK(BM_PlantPeriodVsStep)->Arg(1)->Arg(2)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_IgrfFieldVsDegree(benchmark::State& state) {
  auto c = adcs::astro::IgrfModel::builtin().coefficientsAt(2026.5, static_cast<int>(state.range(0)));
  if (!c) {
    state.SkipWithError("igrf");
    return;
  }
  double lon = 0.0;
  for (auto _ : state) {
    auto b = c->fieldGeocentricNed(6871.2e3, 1.1, lon);
    benchmark::DoNotOptimize(b);
    lon += 0.001;
  }
}
BENCHMARK(BM_IgrfFieldVsDegree)->DenseRange(1, 13, 2);

}  // namespace

BENCHMARK_MAIN();
