// The closed loop in one process over the in-memory bus (issue 6, "Done when"): the plant session and
// the flight executive, each on its own thread and its own mem-bus node, in lock-step. Checks that the
// loop runs (every cycle answered, no lock-step timeout), that the flight software detumbles the
// JNANAM case (the true rate falls) and that two runs with the same seed give identical frame payload
// sequences.
#include <cstdio>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "adcs/daemon/plant_session.hpp"
#include "adcs/daemon/run_config.hpp"
#include "adcs/flight/flight_core.hpp"
#include "adcs/fsw/executive.hpp"
#include "adcs/fsw/param_file.hpp"
#include "adcs/fsw/run_options.hpp"
#include "adcs/plant/config_loader.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"

namespace {

// %.17g, not std::to_string: std::to_string prints "%f", which turned every gain below 5e-7 into 0.
inline std::string exactDecimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace d = adcs::daemon;
namespace p = adcs::protocol;
namespace t = adcs::protocol::transport;
using namespace std::chrono_literals;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct LoopResult {
  std::vector<std::string> payloads;  // every frame the plant sent or received, "ID#HEX", from NMT start on
  std::uint64_t cycles = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t commandsApplied = 0;
  double rate0 = 0.0, rate1 = 0.0;    // |omega_BI_B_radps| true at start and end
  std::optional<p::AdcsMode> lastMode;
  std::uint64_t fswDeadlineMisses = 0;
};

LoopResult runLockstep(const std::string& scenario, double duration_s) {
  LoopResult res;
  auto tables = d::loadScenarioTables(scenario);
  EXPECT_TRUE(tables.has_value()) << (tables ? "" : tables.error().message);
  tables->run.duration_s = duration_s;
  auto cfg = adcs::plant::loadPlantScenarioFile(scenario);
  EXPECT_TRUE(cfg.has_value()) << (cfg ? "" : cfg.error().message());
  auto plant = adcs::plant::Plant::create(*cfg);
  EXPECT_TRUE(plant.has_value());
  res.rate0 = plant->truth().omega_BI_B_radps.norm();

  adcs::flight::FlightParameters fp;
  if (!tables->flight.parametersFile.empty()) {
    const auto pf = std::filesystem::path(scenario).parent_path() / tables->flight.parametersFile;
    auto r = adcs::fsw::applyParameterFile(fp, pf.string());
    EXPECT_TRUE(r.has_value()) << (r ? "" : r.error());
  }
  for (const auto& [name, value] : tables->flight.parameters) {
    auto r = adcs::fsw::applyParameterAssignment(fp, name + "=" + exactDecimal(value));
    EXPECT_TRUE(r.has_value()) << (r ? "" : r.error());
  }
  auto core = adcs::flight::FlightCore::create(fp);
  EXPECT_TRUE(core.has_value());

  auto hub = t::MemBusHub::create();
  auto plantBus = hub->attach("plantd");
  auto fswBus = hub->attach("fsw");

  std::atomic<bool> stop{false};
  adcs::fsw::ExecutiveOptions eo = adcs::fsw::executiveOptions(adcs::daemon::BusTable{}, true);
  eo.heartbeatTimeout_ns = 0;  // OD 0x1016's consumer times
  adcs::fsw::Executive exec(std::move(*core), eo, nullptr);
  std::thread fsw([&] {
    std::vector<p::CanFrame> out;
    exec.boot(nowNs(), out);
    while (!stop.load()) {
      for (const auto& f : out) (void)fswBus->send(f);
      out.clear();
      auto rx = fswBus->receive(5ms);
      const std::int64_t now = nowNs();
      if (rx && *rx) exec.onFrame((*rx)->frame, now, out);
      exec.poll(now, out);
    }
  });

  d::PlantSession session(std::move(*plant), *tables, nullptr, true);
  std::vector<p::CanFrame> out;
  // Wait for the ADCS boot-up heartbeat.
  bool adcs = false;
  for (int i = 0; i < 200 && !adcs; ++i) {
    auto rx = plantBus->receive(10ms);
    if (rx && *rx && (*rx)->frame.id == p::heartbeatCobId(p::NodeId::Adcs)) adcs = true;
  }
  EXPECT_TRUE(adcs);
  const auto sendAll = [&] {
    for (const auto& f : out) {
      (void)plantBus->send(f);
      res.payloads.push_back(p::formatFrameText(f));
    }
    out.clear();
  };
  session.boot(out);
  sendAll();
  while (!session.finished()) {
    session.openCycle(out);
    sendAll();
    const auto end = std::chrono::steady_clock::now() + 2s;
    while (!session.commandReceived() && std::chrono::steady_clock::now() < end) {
      auto rx = plantBus->receive(100ms);
      if (rx && *rx) {
        // The ADCS's pre-operational announcement heartbeats depend on start-up timing: not compared.
        const bool announce = (*rx)->frame.id == p::heartbeatCobId(p::NodeId::Adcs) && (*rx)->frame.data[0] != 0x05;
        if (!announce) res.payloads.push_back(p::formatFrameText((*rx)->frame));
        session.onFrame((*rx)->frame, 0, out);
        sendAll();
      }
    }
    if (!session.commandReceived()) ++res.timeouts;
    session.closeCycle(out);
    sendAll();
  }
  stop.store(true);
  fsw.join();
  res.cycles = session.nodeCounters().cycles;
  res.commandsApplied = session.nodeCounters().commandsApplied;
  res.rate1 = session.plant().truth().omega_BI_B_radps.norm();
  res.lastMode = session.adcs().mode;
  res.fswDeadlineMisses = exec.cycleCounters().deadlineClosed;
  return res;
}

const std::string kScenarios = ADCS_SCENARIO_DIR;
}  // namespace

TEST(IntegrationClosedLoopMem, DetumblingRunsInLockstepAndSlowsTheSpacecraft) {
  const LoopResult r = runLockstep(kScenarios + "/jnanam-detumble.toml", 600.0);
  EXPECT_EQ(r.cycles, 6000u);
  EXPECT_EQ(r.timeouts, 0u);
  EXPECT_EQ(r.commandsApplied, 6000u);  // every SYNC answered by the RPDO echoing it
  EXPECT_EQ(r.fswDeadlineMisses, 0u);   // every cycle stepped with its full sensor set
  ASSERT_TRUE(r.lastMode.has_value());
  EXPECT_EQ(*r.lastMode, p::AdcsMode::Detumbling);
  // B-dot removes rotational energy: after 600 s the true rate is clearly below the initial 0.907 rad/s.
  EXPECT_NEAR(r.rate0, std::sqrt(3.0) * 3.14159265358979 / 6.0, 1e-9);
  EXPECT_LT(r.rate1, 0.9 * r.rate0);
}

TEST(IntegrationClosedLoopMem, SameSeedGivesIdenticalFramePayloads) {
  const LoopResult a = runLockstep(kScenarios + "/jnanam-commissioning.toml", 120.0);
  const LoopResult b = runLockstep(kScenarios + "/jnanam-commissioning.toml", 120.0);
  ASSERT_GT(a.payloads.size(), 1200u * 8u);
  ASSERT_EQ(a.payloads.size(), b.payloads.size());
  for (std::size_t i = 0; i < a.payloads.size(); ++i) {
    ASSERT_EQ(a.payloads[i], b.payloads[i]) << "first difference at frame " << i;
  }
  // The OBC's detumble command at t = 60 s took effect: the ADCS ends in Detumbling.
  ASSERT_TRUE(a.lastMode.has_value());
  EXPECT_EQ(*a.lastMode, p::AdcsMode::Detumbling);
}
