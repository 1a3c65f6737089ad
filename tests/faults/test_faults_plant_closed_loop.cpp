// The plant's own faults in the closed loop (issue 8: each sensor off, stuck, offset, spike, noise x10,
// intermittent; a magnetorquer stuck or open; sun sensors silent in sunlight; corrupt payloads and
// delays beyond the sensor deadline). Each test asserts the outcome docs/reliability.md documents:
// no crash, the fault counted or recorded with its time, the mode, and no loss of control or divergence
// of the estimate where that is the claim. The in-process loop of fault_loop.hpp (simulated clock).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "fault_loop.hpp"

namespace {
using namespace adcs::faults_test;
namespace fl = adcs::flight;
namespace pl = adcs::plant;

constexpr double kStart = 200.0;  // fault window of the Detumbling cases
constexpr double kEnd = 260.0;
constexpr double kRun = 300.0;

std::size_t indexAt(const std::vector<Step>& steps, double t_s) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].t_s >= t_s - 1e-9) return i;
  }
  return steps.size();
}

pl::SensorFault sensorFault(pl::SensorId id, pl::SensorFaultKind kind, Eigen::Vector3d value = Eigen::Vector3d::Zero(),
                            double probability = 1.0) {
  pl::SensorFault f;
  f.sensor = id;
  f.kind = kind;
  f.start_s = kStart;
  f.end_s = kEnd;
  f.value = value;
  f.probability = probability;
  return f;
}

struct LoopRun {
  std::unique_ptr<FaultLoop> loop;
  std::vector<Step> steps;
};

LoopRun runDetumble(std::vector<pl::SensorFault> sensor, std::vector<pl::ActuatorFault> actuator = {},
                double duration = kRun, f::FaultPlan plantFaults = {}) {
  LoopSetup s = makeSetup(kScenarios + "/jnanam-detumble.toml", duration);
  s.sensorFaults = std::move(sensor);
  s.plantFaults = std::move(plantFaults);
  s.editPlant = [actuator](pl::PlantConfig& c) {
    for (const auto& a : actuator) c.actuatorFaults.push_back(a);
  };
  LoopRun r;
  r.loop = std::make_unique<FaultLoop>(s);
  while (!r.loop->session().finished()) r.steps.push_back(r.loop->cycle());
  return r;
}

const LoopRun& faultFree() {
  static const LoopRun r = runDetumble({});
  return r;
}

// Truth rate removed over [a, b) (b at most the last cycle).
double rateRemoved(const std::vector<Step>& v, double a, double b) {
  return v[indexAt(v, a)].rate_radps - v[std::min(indexAt(v, b), v.size() - 1)].rate_radps;
}

// Spread (max - min) of the commanded dipole magnitude over [a, b).
double dipoleSpread(const std::vector<Step>& v, double a, double b) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = indexAt(v, a); i < indexAt(v, b); ++i) {
    lo = std::min(lo, v[i].dipole_Am2);
    hi = std::max(hi, v[i].dipole_Am2);
  }
  return hi - lo;
}

// The fault's start/end events, with their times, in the plant's fault log (RUN_DIR/faults-plant.csv).
void expectRecorded(FaultLoop& loop, const std::string& target, const std::string& kind, double start,
                    double end) {
  const auto& ev = loop.session().faultLog().events();
  ASSERT_EQ(ev.size(), 2u) << target << " " << kind;
  EXPECT_TRUE(ev[0].start);
  EXPECT_EQ(ev[0].target, target);
  EXPECT_EQ(ev[0].kind, kind);
  EXPECT_NEAR(ev[0].t_s, start, 1e-9);
  EXPECT_FALSE(ev[1].start);
  EXPECT_NEAR(ev[1].t_s, end, 1e-9);
  std::ostringstream csv;
  loop.session().faultLog().writeCsv(csv);
  EXPECT_NE(csv.str().find(",start," + target + "," + kind + ","), std::string::npos) << csv.str();
}

// ---------------------------------------------------------------------------------------------------
// Magnetometer off (frames flagged invalid): as the silent case of the bus test, but "invalid" rather
// than "missing": no actuation, Stand-by after 5 s, back to Detumbling 5 s after it returns.
TEST(FaultsPlant, MagnetometerOffFallsBackAndRecovers) {
  const LoopRun r = runDetumble({sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::Off)});
  const auto& v = r.steps;
  for (std::size_t i = indexAt(v, kStart); i < indexAt(v, kEnd); ++i) {
    ASSERT_TRUE(v[i].stepped);
    EXPECT_FALSE(v[i].sensorValidity & fl::kSensorMag) << v[i].t_s;
    EXPECT_EQ(v[i].enableMask, 0u) << v[i].t_s;
  }
  EXPECT_EQ(v[indexAt(v, kStart + 5.0)].mode, fl::Mode::Standby);
  EXPECT_EQ(v[indexAt(v, kEnd + 4.8)].mode, fl::Mode::Standby);
  EXPECT_EQ(v[indexAt(v, kEnd + 5.0)].mode, fl::Mode::Detumbling);
  EXPECT_NE(v[indexAt(v, kEnd + 6.0)].enableMask, 0u);
  EXPECT_EQ(r.loop->exec().cycleCounters().deadlineClosed, 0u);  // invalid, not missing: the frames came
  EXPECT_GE(r.loop->exec().core().outputs().faults.magUnusable, 600u);
  expectRecorded(*r.loop, "magnetometer", "off", kStart, kEnd);
}

// Magnetometer stuck (the last sample repeated, flagged valid): not detectable as such (no stuck-value
// test in the seeds); the B-dot derivative of a frozen field is zero, so within a few filter time
// constants the command is reduced to its constant part (the residual-dipole compensation of
// flight/core): the fault costs control time, it never drives a varying, wrong torque.
TEST(FaultsPlant, MagnetometerStuckStopsActuationHarmlessly) {
  const LoopRun r = runDetumble({sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::Stuck)});
  const auto& v = r.steps;
  for (std::size_t i = indexAt(v, kStart); i < indexAt(v, kEnd); ++i) {
    EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
  }
  const double spreadRef = dipoleSpread(faultFree().steps, kStart + 3.0, kEnd);
  const double spread = dipoleSpread(v, kStart + 3.0, kEnd);
  std::printf("stuck magnetometer: dipole spread %.2e A m^2 (fault-free %.3f); rate %.4f -> %.4f rad/s over the window\n",
              spread, spreadRef, v[indexAt(v, kStart)].rate_radps, v[indexAt(v, kEnd)].rate_radps);
  EXPECT_GT(spreadRef, 0.05);
  EXPECT_LT(spread, 0.05 * spreadRef);  // measured 1.2e-3 of 0.22
  // Control resumes when the field moves again.
  EXPECT_GT(dipoleSpread(v, kEnd + 1.0, kEnd + 10.0), 0.05);
  EXPECT_GT(rateRemoved(v, kEnd, kRun), 0.5 * rateRemoved(faultFree().steps, kEnd, kRun));
  expectRecorded(*r.loop, "magnetometer", "stuck", kStart, kEnd);
}

// Magnetometer offset (20 uT hard-iron step on x): B-dot differentiates it away, detumbling goes on at
// the fault-free pace (the step itself is one large derivative sample, saturated).
TEST(FaultsPlant, MagnetometerOffsetKeepsDetumbling) {
  const LoopRun r = runDetumble({sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::Offset, Eigen::Vector3d(20e-6, 0, 0))});
  const auto& v = r.steps;
  for (std::size_t i = indexAt(v, 100.0); i < v.size(); ++i) EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
  const double ref = rateRemoved(faultFree().steps, kStart, kRun), got = rateRemoved(v, kStart, kRun);
  std::printf("offset magnetometer: rate removed %.5f vs %.5f rad/s fault-free\n", got, ref);
  ASSERT_GT(ref, 0.0);
  EXPECT_GE(got, 0.7 * ref);
  expectRecorded(*r.loop, "magnetometer", "offset", kStart, kEnd);
}

// Magnetometer spikes (p = 0.05 per sample, 50 uT) and noise x10: the controller keeps its mode and
// removes rate at no less than half the fault-free pace.
TEST(FaultsPlant, MagnetometerSpikesAndNoiseKeepControl) {
  for (const auto& f : {sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::Spike, Eigen::Vector3d(50e-6, 50e-6, 50e-6), 0.05),
                        sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::NoiseScale, Eigen::Vector3d(10, 0, 0))}) {
    const LoopRun r = runDetumble({f});
    const auto& v = r.steps;
    for (std::size_t i = indexAt(v, 100.0); i < v.size(); ++i) {
      ASSERT_TRUE(v[i].stepped);
      EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
      EXPECT_TRUE(std::isfinite(v[i].dipole_Am2));
    }
    const double ref = rateRemoved(faultFree().steps, kStart, kEnd), got = rateRemoved(v, kStart, kEnd);
    std::printf("%s magnetometer: rate removed in the window %.5f vs %.5f rad/s fault-free\n",
                adcs::daemon::toString(f.kind).c_str(), got, ref);
    EXPECT_GE(got, 0.5 * ref);
    expectRecorded(*r.loop, "magnetometer", adcs::daemon::toString(f.kind), kStart, kEnd);
  }
}

// Magnetometer intermittent (30 % of the samples flagged invalid): each such cycle without actuation,
// the mode kept (never 5 s of continuous failure), detumbling goes on.
TEST(FaultsPlant, MagnetometerIntermittentSkipsCyclesKeepsMode) {
  const LoopRun r = runDetumble({sensorFault(pl::SensorId::Magnetometer, pl::SensorFaultKind::Intermittent, Eigen::Vector3d::Zero(), 0.3)});
  const auto& v = r.steps;
  std::size_t invalid = 0, n = 0;
  for (std::size_t i = indexAt(v, kStart); i < indexAt(v, kEnd); ++i) {
    ++n;
    EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
    if (!(v[i].sensorValidity & fl::kSensorMag)) {
      ++invalid;
      EXPECT_EQ(v[i].enableMask, 0u) << v[i].t_s;
    }
  }
  EXPECT_GT(invalid, n * 20 / 100);
  EXPECT_LT(invalid, n * 40 / 100);
  EXPECT_GT(rateRemoved(v, kStart, kRun), 0.0);
  expectRecorded(*r.loop, "magnetometer", "intermittent", kStart, kEnd);
}

// Gyroscope faults in Detumbling (off, stuck, noise x10): the JNANAM B-dot law needs only the
// magnetometer, so Detumbling goes on in the same mode at the fault-free pace (the commands differ in
// the last bits only: the gyro enters the B-dot path through flight/core's rate bookkeeping).
TEST(FaultsPlant, GyroscopeFaultsDoNotStopBdot) {
  const double ref = rateRemoved(faultFree().steps, kStart, kEnd);
  for (const auto kind : {pl::SensorFaultKind::Off, pl::SensorFaultKind::Stuck, pl::SensorFaultKind::NoiseScale}) {
    const LoopRun r = runDetumble({sensorFault(pl::SensorId::Gyroscope, kind, Eigen::Vector3d(10, 0, 0))});
    const auto& v = r.steps;
    for (std::size_t i = indexAt(v, kStart); i < indexAt(v, kEnd); ++i) {
      ASSERT_TRUE(v[i].stepped);
      EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
      EXPECT_NE(v[i].enableMask, 0u) << v[i].t_s;
      if (kind == pl::SensorFaultKind::Off) {
        EXPECT_FALSE(v[i].sensorValidity & fl::kSensorGyro);
      }
    }
    const double got = rateRemoved(v, kStart, kEnd);
    std::printf("gyro %s: rate removed in the window %.5f vs %.5f rad/s fault-free\n", adcs::daemon::toString(kind).c_str(),
                got, ref);
    EXPECT_NEAR(got, ref, 0.05 * ref);
    expectRecorded(*r.loop, "gyroscope", adcs::daemon::toString(kind), kStart, kEnd);
  }
}

// Magnetorquer faults: the flight software has no current feedback per coil in the ICD, so it cannot
// see them; an open coil leaves two axes of B-dot, which keep removing rate; a coil stuck at full duty
// is a constant dipole, whose torque averages out in the rotating field. Both: mode kept, no crash,
// the loop answers every cycle, and detumbling resumes at the fault-free pace after the window.
TEST(FaultsPlant, MagnetorquerOpenOrStuck) {
  for (const auto kind : {pl::ActuatorFaultKind::Open, pl::ActuatorFaultKind::Stuck}) {
    pl::ActuatorFault a;
    a.coil = 0;
    a.kind = kind;
    a.start_s = kStart;
    a.end_s = kEnd;
    if (kind == pl::ActuatorFaultKind::Stuck) a.stuckDuty = 1.0;
    const LoopRun r = runDetumble({}, {a});
    const auto& v = r.steps;
    for (std::size_t i = indexAt(v, 100.0); i < v.size(); ++i) {
      ASSERT_TRUE(v[i].stepped);
      EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
    }
    EXPECT_EQ(r.loop->session().nodeCounters().commandTimeouts, 0u);
    const double ref = rateRemoved(faultFree().steps, kStart, kEnd), got = rateRemoved(v, kStart, kEnd);
    std::printf("coil 0 %s: rate removed in the window %.5f vs %.5f rad/s fault-free\n",
                adcs::daemon::toString(kind).c_str(), got, ref);
    if (kind == pl::ActuatorFaultKind::Open) {
      EXPECT_GT(got, 0.2 * ref);  // two coils still work
    }
    EXPECT_LT(v.back().rate_radps, v[indexAt(v, 100.0)].rate_radps);
    expectRecorded(*r.loop, "coil0", adcs::daemon::toString(kind), kStart, kEnd);
  }
}

// Corrupted magnetometer payloads (one random data bit of 5 % of the frames, 200..230 s) and frames
// delayed beyond the sensor deadline (10 % of the gyro frames by 70 ms, 230..260 s). A corrupt frame is
// decoded as what it says (CAN's CRC would catch it on a real bus; the decorator models a node sending
// garbage): either a plausible sample the B-dot filter absorbs, or undecodable / carrying a wrong
// counter, then counted and its cycle stepped at the deadline without it. A late frame closes its cycle
// at the deadline and is counted stale when it comes. The mode is kept and control goes on.
TEST(FaultsPlant, CorruptAndLateFramesInTheLoop) {
  LoopSetup s = makeSetup(kScenarios + "/jnanam-detumble.toml", kRun);
  s.plantFaults.seed = 9;
  s.plantFaults.rules.push_back(*f::parseFaultSpec("corrupt:ids=0x191,probability=0.05,bits=1,start_s=200,end_s=230"));
  s.plantFaults.rules.push_back(*f::parseFaultSpec("delay:ids=0x291,probability=0.1,delay_s=0.07,start_s=230,end_s=260"));
  FaultLoop loop(s);
  std::vector<Step> v;
  struct Snap {
    std::uint64_t closed, stale, decode;
  };
  const auto snap = [&] {
    return Snap{loop.exec().cycleCounters().deadlineClosed, loop.exec().cycleCounters().stalePdos,
                loop.exec().counters().decodeErrors};
  };
  Snap at200{}, at230{}, at260{};
  while (!loop.session().finished()) {
    const double t = static_cast<double>(loop.session().t_ns()) * 1e-9;
    if (std::abs(t - 200.0) < 1e-6) at200 = snap();
    if (std::abs(t - 230.0) < 1e-6) at230 = snap();
    if (std::abs(t - 260.0) < 1e-6) at260 = snap();
    v.push_back(loop.cycle());
  }
  for (std::size_t i = indexAt(v, 100.0); i < v.size(); ++i) {
    ASSERT_TRUE(v[i].stepped);
    EXPECT_EQ(v[i].mode, fl::Mode::Detumbling) << v[i].t_s;
    EXPECT_TRUE(std::isfinite(v[i].dipole_Am2));
  }
  const auto fc = loop.plantBus().faultCounters();
  const auto corrupt = fc.of(f::FaultKind::Corrupt), delayed = fc.of(f::FaultKind::Delay);
  EXPECT_GT(corrupt, 8u);
  EXPECT_GT(delayed, 15u);
  // Corrupt window: every cycle closed at the deadline lost its magnetometer frame to an undecodable or
  // wrong-counter corruption, and no more cycles than corrupted frames.
  const auto closedC = at230.closed - at200.closed, staleC = at230.stale - at200.stale, decodeC = at230.decode - at200.decode;
  EXPECT_EQ(closedC, staleC + decodeC);
  EXPECT_LE(closedC, corrupt);
  // Delay window: exactly one deadline-closed cycle and one stale frame per delayed frame.
  EXPECT_EQ(at260.closed - at230.closed, delayed);
  EXPECT_EQ(at260.stale - at230.stale, delayed);
  const double ref = rateRemoved(faultFree().steps, kStart, kEnd), got = rateRemoved(v, kStart, kEnd);
  std::printf("corrupt mag: %llu corrupted (%llu cycles without it); late gyro: %llu delayed; rate removed %.5f vs %.5f "
              "fault-free\n",
              static_cast<unsigned long long>(corrupt), static_cast<unsigned long long>(closedC),
              static_cast<unsigned long long>(delayed), got, ref);
  EXPECT_GE(got, 0.5 * ref);
}

// ---------------------------------------------------------------------------------------------------
// Sun sensors silent in sunlight for 60 s in Nominal (jnanam-nominal, all three sun-sensor PDOs): the
// estimator goes on with the magnetometer and the gyro only, Nominal is kept, and the attitude knowledge
// does not diverge (AKE during the outage within 2x the fault-free worst case + 2 deg).
TEST(FaultsPlant, SunSensorsSilentInSunlightMagnetometerOnly) {
  const double a = 100.0, b = 160.0;
  LoopSetup clean = makeSetup(kScenarios + "/jnanam-nominal.toml", 200.0);
  // Estimator resets inside the outage window.
  const auto run = [&](FaultLoop& l, std::vector<Step>& out) {
    std::uint32_t atA = 0, atB = 0;
    while (!l.session().finished()) {
      const double t = static_cast<double>(l.session().t_ns()) * 1e-9;
      if (std::abs(t - a) < 1e-6) atA = l.exec().core().outputs().faults.estimatorResets;
      if (std::abs(t - b) < 1e-6) atB = l.exec().core().outputs().faults.estimatorResets;
      out.push_back(l.cycle());
    }
    return atB - atA;
  };
  FaultLoop ref(clean);
  std::vector<Step> vr;
  const auto resetsRef = run(ref, vr);
  LoopSetup s = clean;
  s.plantFaults.seed = 3;
  s.plantFaults.rules.push_back(*f::parseFaultSpec("silent:ids=0x192+0x292+0x392,start_s=100,end_s=160"));
  FaultLoop loop(s);
  std::vector<Step> v;
  const auto resets = run(loop, v);
  double akeRef = 0, akeGot = 0;
  std::size_t sunlit = 0;
  for (std::size_t i = indexAt(v, a); i < indexAt(v, b); ++i) {
    ASSERT_TRUE(v[i].stepped);
    EXPECT_EQ(v[i].mode, fl::Mode::Nominal) << v[i].t_s;
    EXPECT_FALSE(v[i].sensorValidity & fl::kSensorSun) << v[i].t_s;
    EXPECT_EQ(v[i].estimator, fl::EstimatorState::Running) << v[i].t_s;
    if (v[i].sunFraction >= 1.0) ++sunlit;
    akeRef = std::max(akeRef, vr[i].ake_deg);
    akeGot = std::max(akeGot, v[i].ake_deg);
  }
  EXPECT_EQ(sunlit, indexAt(v, b) - indexAt(v, a));  // the whole outage is in sunlight
  std::printf("sun sensors silent 100..160 s in sunlight: max AKE %.2f deg (fault-free %.2f deg)\n", akeGot, akeRef);
  EXPECT_LE(akeGot, 2.0 * akeRef + 2.0);
  EXPECT_EQ(resets, 0u) << "fault-free: " << resetsRef;  // the MEKF never restarted during the outage
}

}  // namespace
