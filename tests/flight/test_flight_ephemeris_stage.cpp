// Pipeline stage "ephemeris" (ephemeris_stage.hpp): eclipse and the sun's use by the estimator from the
// shadow model and the photodiodes, the hold in Safe, the error flag.
#include <gtest/gtest.h>

#include "adcs/flight/ephemeris_stage.hpp"
#include "flight_truth_sim.hpp"

using namespace adcs::flight;
using namespace adcs::flight::testsim;

TEST(FlightEphemerisStage, EclipseAndSunUseFromTheModelAndThePhotodiodes) {
  EphemerisStage stage(adcs::astro::IgrfModel::builtin());
  FlightParameters p;
  TruthSim sim(SimOptions{});
  const CycleInputs in = sim.sense(0.0, 0);
  CycleTime t;
  t.jdUtcDay = in.time.epochJdUtcDay;
  t.jdUtcFraction = in.time.epochJdUtcFraction;
  ProcessedSensors lit;
  lit.gnssUsable = true;
  lit.sunUsable = true;
  lit.sun.lit = true;
  const Environment env = stage.update(t, in, lit, p, false);
  ASSERT_TRUE(env.eph.orbitValid);
  ASSERT_TRUE(env.eph.sunValid);
  EXPECT_FALSE(env.updateFailed);
  // The dawn-dusk orbit of the default sim is sunlit at its start.
  ASSERT_EQ(env.eph.shadow, adcs::astro::ShadowState::Sunlit);
  EXPECT_TRUE(env.sunVisible);
  EXPECT_FALSE(env.eclipse);
  EXPECT_TRUE(env.sunForEstimator);
  // Photodiodes dark in sunlight (a fault or a shadowing panel): not visible, but no eclipse by the model.
  ProcessedSensors dark = lit;
  dark.sun.lit = false;
  const Environment d = stage.update(t, in, dark, p, false);
  EXPECT_FALSE(d.sunVisible);
  EXPECT_FALSE(d.eclipse);
  EXPECT_FALSE(d.sunForEstimator);
  // Without the model, the photodiodes decide.
  p.ephemeris.useEclipseModel = false;
  EXPECT_TRUE(stage.update(t, in, dark, p, false).eclipse);
}

TEST(FlightEphemerisStage, SafeKeepsTheLastStateWithoutEvaluating) {
  EphemerisStage stage(adcs::astro::IgrfModel::builtin());
  const FlightParameters p;
  TruthSim sim(SimOptions{});
  const CycleInputs in = sim.sense(0.0, 0);
  CycleTime t;
  t.jdUtcDay = in.time.epochJdUtcDay;
  t.jdUtcFraction = in.time.epochJdUtcFraction;
  ProcessedSensors s;
  s.gnssUsable = true;
  const Environment first = stage.update(t, in, s, p, false);
  ASSERT_TRUE(first.eph.orbitValid);
  CycleTime later = t;
  later.jdUtcFraction += 100.0 / 86400.0;
  const Environment safe = stage.update(later, sim.sense(100.0, 100'000'000'000LL), s, p, true);
  EXPECT_EQ(safe.eph.r_I_m, first.eph.r_I_m) << "Safe: the sensors are off, the state is the last one";
}
