// bench_plant: one 100 ms control period (10 RK4 substeps of 10 ms) with every model on: SGP4, IGRF-14,
// sun, shadow, gravity gradient, aerodynamics, SRP, residual dipole, torque noise, magnetorquers, albedo and
// all sensors with noise. Target (issue 4): <= 20 us in the release build. Recorded in docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "adcs/plant/config_loader.hpp"
#include "adcs/plant/environment.hpp"
#include "adcs/plant/plant.hpp"

namespace {

adcs::plant::PlantConfig loadConfig(const char* spacecraft) {
  const std::string text = std::string("[spacecraft]\nname = \"") + spacecraft +
                           "\"\n[initial]\nomega_BI_B_dps = [3.0, -2.0, 1.0]\n";
  auto t = adcs::plant::parseToml(text, "bench");
  auto c = adcs::plant::loadPlantScenario(*t);
  if (!c) std::abort();
  return *c;
}

void runPeriods(benchmark::State& state, const char* spacecraft) {
  auto plant = adcs::plant::Plant::create(loadConfig(spacecraft));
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
  state.counters["substeps"] = 10;
}

void BM_PlantControlPeriod_Jnanam(benchmark::State& state) { runPeriods(state, "jnanam"); }
void BM_PlantControlPeriod_Pegasus(benchmark::State& state) { runPeriods(state, "pegasus"); }
BENCHMARK(BM_PlantControlPeriod_Jnanam)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlantControlPeriod_Pegasus)->Unit(benchmark::kMicrosecond);

// Breakdown: the environment sample taken once per period (SGP4 + IGRF-14 degree 13 + sun + shadow).
void BM_PlantEphemerisSample(benchmark::State& state) {
  auto eph = adcs::plant::makeAstroEphemeris(loadConfig("jnanam"));
  if (!eph) {
    state.SkipWithError(eph.error().message().c_str());
    return;
  }
  std::int64_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize((*eph)->at(t).magField_I_T);
    t += 100'000'000;
  }
}
BENCHMARK(BM_PlantEphemerisSample)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
