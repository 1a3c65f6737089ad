// adcs-plantd's session: when a magnetorquer command takes effect, what a missing command does, and
// the frames that open a cycle (docs/running.md "Time model and pacing").
#include <gtest/gtest.h>

#include "adcs/daemon/plant_session.hpp"
#include "adcs/daemon/run_config.hpp"
#include "adcs/plant/config_loader.hpp"
#include "adcs/protocol/codec.hpp"

namespace {
namespace d = adcs::daemon;
namespace p = adcs::protocol;
const std::string kScenario = std::string(ADCS_SCENARIO_DIR) + "/jnanam-detumble.toml";

struct Fixture {
  d::ScenarioTables tables;
  adcs::plant::Plant plant;
};
Fixture make() {
  auto t = d::loadScenarioTables(kScenario);
  auto c = adcs::plant::loadPlantScenarioFile(kScenario);
  auto pl = adcs::plant::Plant::create(*c);
  return {*t, std::move(*pl)};
}
p::CanFrame command(std::uint8_t counter, double duty) {
  p::MtqCommand m;
  m.duty = {duty, -duty, duty};
  m.enabled = {true, true, true};
  m.syncCounter = counter;
  return p::encode(m);
}
}  // namespace

TEST(DaemonSession, LockstepCommandTakesEffectAfterTheComputeLatency) {
  Fixture f = make();
  adcs::plant::Plant reference = f.plant;  // a copy continues bit-identically
  d::PlantSession s(std::move(f.plant), f.tables, nullptr, /*lockstep=*/true);
  std::vector<p::CanFrame> out;
  s.boot(out);  // NMT start: a driver that is not Operational drives nothing
  out.clear();
  s.openCycle(out);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().id, p::cob::kSync);
  EXPECT_EQ(out.front().data[0], 1);  // SYNC counter starts at 1
  s.onFrame(command(1, 0.5), 0, out);
  ASSERT_TRUE(s.commandReceived());
  s.closeCycle(out);
  // Reference: 10 ms (the default [bus] compute_latency_s) with the coils off, then 90 ms with the command.
  adcs::plant::MtqCommand cmd;
  cmd.duty = {0.5, -0.5, 0.5};
  cmd.enableMask = 0b111;
  reference.advance(10'000'000, adcs::plant::MtqCommand{});
  reference.advance(90'000'000, cmd);
  EXPECT_EQ(s.plant().truth().t_ns, 100'000'000);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.plant().truth().q_BI[i], reference.truth().q_BI[i]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.plant().truth().omega_BI_B_radps[i], reference.truth().omega_BI_B_radps[i]);
}

TEST(DaemonSession, StaleCommandIsIgnoredAndAMissingOneForcesTheCoilsOff) {
  Fixture f = make();
  d::PlantSession s(std::move(f.plant), f.tables, nullptr, true);
  std::vector<p::CanFrame> out;
  s.boot(out);
  out.clear();
  s.openCycle(out);  // SYNC 1
  s.onFrame(command(1, 0.5), 0, out);
  s.closeCycle(out);
  out.clear();
  s.openCycle(out);  // SYNC 2
  out.clear();
  s.onFrame(command(1, 0.9), 0, out);  // answers the previous SYNC: stale
  EXPECT_FALSE(s.commandReceived());
  EXPECT_EQ(s.nodeCounters().commandsStale, 1u);
  s.closeCycle(out);  // no command for SYNC 2
  EXPECT_EQ(s.nodeCounters().commandTimeouts, 1u);
  ASSERT_EQ(out.size(), 1u);  // EMCY 0x8250 (RPDO timeout) from the magnetorquer driver, once
  const auto em = p::decode(out[0]);
  ASSERT_TRUE(em.has_value());
  ASSERT_TRUE(std::holds_alternative<p::Emergency>(*em));
  EXPECT_EQ(std::get<p::Emergency>(*em).node, p::NodeId::Mtq);
  EXPECT_EQ(std::get<p::Emergency>(*em).errorCode, p::emcy::kRpdoTimeout);
  out.clear();
  s.openCycle(out);
  out.clear();
  s.closeCycle(out);  // a second missing command: counted, no second EMCY
  EXPECT_EQ(s.nodeCounters().commandTimeouts, 2u);
  EXPECT_TRUE(out.empty());
  // The coils are off: the plant's magnetorquer dipole is zero.
  EXPECT_EQ(s.plant().truth().dipole_B_Am2.norm(), 0.0);
}

TEST(DaemonSession, WholeSecondCyclesCarryTimeGnssBatteryAndHeartbeats) {
  Fixture f = make();
  d::PlantSession s(std::move(f.plant), f.tables, nullptr, true);
  std::vector<p::CanFrame> boot;
  s.boot(boot);  // boot-up heartbeats and NMT start: the nodes become Operational
  std::vector<p::CanFrame> out;
  s.openCycle(out);
  std::vector<std::uint32_t> ids;
  for (const auto& fr : out) ids.push_back(fr.id);
  const std::vector<std::uint32_t> expected{p::cob::kSync,           p::cob::kTime,           p::cob::kGnssX,
                                            p::cob::kGnssY,          p::cob::kGnssZ,          p::cob::kBattery,
                                            p::cob::kMagnetometer,   p::cob::kGyroscope,      p::cob::kImuTemperature,
                                            p::cob::kSunSensorGroup0, p::cob::kSunSensorGroup1, p::cob::kSunSensorGroup2};
  ASSERT_GE(ids.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(ids[i], expected[i]) << i;
  EXPECT_NE(std::find(ids.begin(), ids.end(), p::heartbeatCobId(p::NodeId::Bmx160)), ids.end());
  // The next cycle (not a whole second) has only SYNC and the 10 Hz set (and the OBC's TLE upload SDO).
  s.onFrame(command(1, 0.0), 0, out);
  s.closeCycle(out);
  out.clear();
  s.openCycle(out);
  std::size_t n10 = 0;
  for (const auto& fr : out) n10 += fr.id == p::cob::kAdcsSdoRequest ? 0u : 1u;
  EXPECT_EQ(n10, 7u);  // SYNC + magnetometer, gyroscope, temperature, 3 sun groups
}

// CiA 301 on the emulated nodes (issue 15): the OBC boots and resets communication before it looks for
// the ADCS; a node reset answers with its boot-up at once, and its heartbeat timer restarts from it
// (1000 ms of bus time, whatever the other nodes do).
TEST(DaemonSession, EmulatedNodesAnswerResetWithBootUpAndKeepTheirOwnTimers) {
  Fixture f = make();
  d::PlantSession s(std::move(f.plant), f.tables, nullptr, true);
  std::vector<p::CanFrame> out;
  s.masterBoot(out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, p::heartbeatCobId(p::NodeId::Obc));
  EXPECT_EQ(out[0].data[0], 0x00);
  EXPECT_EQ(out[1].id, p::cob::kNmt);
  EXPECT_EQ(out[1].data[0], 0x82);  // reset communication
  EXPECT_EQ(out[1].data[1], 0x00);  // all nodes
  out.clear();
  s.boot(out);
  std::vector<int> bmxHeartbeats, bmxBootUps, sunHeartbeats;
  for (int k = 0; k < 40; ++k) {
    out.clear();
    s.openCycle(out);
    if (k == 15) s.onFrame(p::encode(p::NmtCommand{p::NmtCommandSpecifier::ResetNode, 0x11}), 0, out);
    for (const auto& fr : out) {
      if (fr.id == p::heartbeatCobId(p::NodeId::Bmx160)) (fr.data[0] == 0 ? bmxBootUps : bmxHeartbeats).push_back(k);
      if (fr.id == p::heartbeatCobId(p::NodeId::SunEps)) sunHeartbeats.push_back(k);
    }
    s.closeCycle(out);
  }
  EXPECT_EQ(bmxBootUps, (std::vector<int>{15}));
  EXPECT_EQ(bmxHeartbeats, (std::vector<int>{0, 10, 25, 35}));  // one period after its boot-up
  EXPECT_EQ(sunHeartbeats, (std::vector<int>{0, 10, 20, 30}));
}
