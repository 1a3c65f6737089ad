// Pipeline stage "sensor processing" (sensor_stage.hpp): the B-dot filter across magnetometer gaps
// (bridged up to detumble.bdotMaxGap, restarted beyond), held in Safe, restarted by a time jump.
#include <cmath>

#include <gtest/gtest.h>

#include "adcs/flight/sensor_stage.hpp"

using namespace adcs::flight;

namespace {
// A field turning at 0.02 rad/s about body z: eq. 3 sees 0.02 rad/s (the rate normal to b).
CycleInputs fieldAt(double t_s, bool present = true) {
  CycleInputs in;
  in.magnetometer.status = {present, !present};
  in.magnetometer.sampleCount = 1;
  const double a = 0.02 * t_s;
  in.magnetometer.magField_S_T[0] = Vec3(30e-6 * std::cos(a), -30e-6 * std::sin(a), 10e-6);
  return in;
}
}  // namespace

TEST(FlightSensorStage, BdotRateFromTheTurningField) {
  SensorStage stage;
  const FlightParameters p;
  SensedState s;
  for (int k = 0; k < 600; ++k) s = stage.process(fieldAt(0.1 * k), p, 0.1, false);
  ASSERT_TRUE(s.sensors.magUsable);
  ASSERT_TRUE(s.bdotReady);
  EXPECT_NEAR(s.omegaBdot_B_radps.z(), 0.02 * 0.9, 0.002) << "eq. 3: the rate normal to b, 0.02 x (1 - bz^2 / b^2)";
  EXPECT_NEAR(s.omegaBdot_B_radps.norm(), s.omegaBdot_B_radps.z() / std::cos(std::atan2(10.0, 30.0)), 1e-3);
}

TEST(FlightSensorStage, GapsAreBridgedUpToTheParameterAndRestartBeyond) {
  for (const double maxGap_s : {1.0, 3.0}) {
    FlightParameters p;
    p.detumble.bdotMaxGap_s = maxGap_s;
    SensorStage stage;
    for (int k = 0; k < 100; ++k) stage.process(fieldAt(0.1 * k), p, 0.1, false);
    // 1.5 s without a magnetometer sample.
    SensedState s;
    for (int k = 100; k < 115; ++k) s = stage.process(fieldAt(0.1 * k, false), p, 0.1, false);
    EXPECT_FALSE(s.sensors.magUsable);
    EXPECT_EQ(s.bdotReady, maxGap_s > 1.5) << "a 1.5 s gap with bdotMaxGap " << maxGap_s;
    s = stage.process(fieldAt(11.5), p, 0.1, false);
    EXPECT_EQ(s.bdotReady, maxGap_s > 1.5) << "bridged: the difference spans the gap; else it restarts";
  }
}

TEST(FlightSensorStage, SafeHoldsTheFilterAndAJumpRestartsIt) {
  const FlightParameters p;
  SensorStage stage;
  SensedState s;
  for (int k = 0; k < 100; ++k) s = stage.process(fieldAt(0.1 * k), p, 0.1, false);
  const Vec3 held = s.omegaBdot_B_radps;
  s = stage.process(fieldAt(10.0), p, 0.1, true);
  EXPECT_TRUE(s.bdotReady);
  EXPECT_EQ(s.omegaBdot_B_radps, held) << "in Safe the magnetometer is off: no update";
  stage.restartDifferences();
  s = stage.process(fieldAt(10.1), p, 0.1, false);
  EXPECT_FALSE(s.bdotReady);
}
