#pragma once
// A deterministic closed loop for fault tests: the plant session (daemon/) and the flight executive
// (flight/app) in ONE thread on three nodes of an in-memory bus (plant, fsw, a passive monitor), each
// process node wrapped in a FaultyBus. Time is a simulated clock shared by both sides and the
// decorators, advanced by the loop exactly as real time would pass (SYNC every 100 ms, the sensor
// deadline 50 ms after SYNC, watchdogs on the same clock), so real-time semantics are exercised without
// wall-clock flakiness and every run with the same seeds is identical. The processes' own objects are
// used unchanged; only the main loops are replaced (their logic is the processes engineer's).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adcs/daemon/plant_session.hpp"
#include "adcs/daemon/run_config.hpp"
#include "adcs/flight/flight_core.hpp"
#include "adcs/fsw/executive.hpp"
#include "adcs/fsw/param_file.hpp"
#include "adcs/fsw/run_options.hpp"
#include "adcs/plant/config_loader.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/faults/faulty_bus.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"

namespace adcs::faults_test {

namespace d = adcs::daemon;
namespace p = adcs::protocol;
namespace t = adcs::protocol::transport;
namespace f = adcs::protocol::faults;

inline const std::string kScenarios = ADCS_SCENARIO_DIR;

// %.17g, not std::to_string: std::to_string prints "%f", which turned every gain below 5e-7 into 0.
inline std::string exactDecimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct LoopSetup {
  std::string scenario;
  double duration_s = 0.0;             // replaces [run] duration_s (0: keep)
  f::FaultPlan plantFaults;            // on what the plant node sends / receives
  f::FaultPlan fswFaults;              // on what the flight node sends / receives
  std::vector<plant::SensorFault> sensorFaults;  // appended to the scenario's plant faults
  std::function<void(plant::PlantConfig&)> editPlant;
  int syncLossPeriods = 0;             // 0: the scenario's [bus] sync_loss_periods (watchdog stage 1)
  int syncStandbyPeriods = 0;          // 0: the scenario's [bus] sync_standby_periods (stage 2)
  bool lockstepExecutive = false;      // the executive's lock-step options (relaxed watchdog, long deadline)
};

inline LoopSetup makeSetup(std::string scenario, double duration_s) {
  LoopSetup s;
  s.scenario = std::move(scenario);
  s.duration_s = duration_s;
  return s;
}

struct Step {  // what one control cycle produced, as the bus and the processes saw it
  std::uint64_t k = 0;
  double t_s = 0.0;
  std::optional<flight::Mode> mode;   // flight core output of the cycle, if it stepped
  std::uint16_t sensorValidity = 0;
  std::uint8_t enableMask = 0;
  bool stepped = false;
  double ape_deg = std::numeric_limits<double>::quiet_NaN();               // truth vs commanded attitude (flight's q_TI) at the cycle start
  double sunFraction = 1.0;
  double rate_radps = 0.0;            // truth |omega_BI_B_radps| at the cycle start
  double ake_deg = std::numeric_limits<double>::quiet_NaN();  // truth vs estimated q_BI (estimator running)
  double dipole_Am2 = 0.0;            // |commanded dipole| of the cycle
  flight::EstimatorState estimator = flight::EstimatorState::Off;
};

class FaultLoop {
 public:
  explicit FaultLoop(LoopSetup s) : setup_(std::move(s)) {
    auto tables = d::loadScenarioTables(setup_.scenario);
    if (!tables) throw std::runtime_error(tables.error().message);
    tables_ = *tables;
    if (setup_.duration_s > 0) tables_.run.duration_s = setup_.duration_s;
    auto cfg = plant::loadPlantScenarioFile(setup_.scenario);
    if (!cfg) throw std::runtime_error(cfg.error().message());
    for (const auto& sf : setup_.sensorFaults) cfg->sensorFaults.push_back(sf);
    if (setup_.editPlant) setup_.editPlant(*cfg);
    plantConfig_ = *cfg;

    flight::FlightParameters fp;
    if (!tables_.flight.parametersFile.empty()) {
      const auto pf = std::filesystem::path(setup_.scenario).parent_path() / tables_.flight.parametersFile;
      auto r = fsw::applyParameterFile(fp, pf.string());
      if (!r) throw std::runtime_error(r.error());
    }
    for (const auto& [name, value] : tables_.flight.parameters) {
      auto r = fsw::applyParameterAssignment(fp, name + "=" + exactDecimal(value));
      if (!r) throw std::runtime_error(r.error());
    }
    params_ = fp;

    hub_ = t::MemBusHub::create(1u << 18);
    hub_->setClock([this] { return now_; });
    f::FaultyBusOptions po;
    po.clock_ns = [this] { return now_; };
    po.name = "plant";
    plantBus_ = std::make_unique<f::FaultyBus>(hub_->attach("plantd"), setup_.plantFaults, po);
    po.name = "fsw";
    fswBus_ = std::make_unique<f::FaultyBus>(hub_->attach("fsw"), setup_.fswFaults, po);
    monitor_ = hub_->attach("monitor");
    startFsw();
    startPlant();
  }

  void startFsw() {
    auto core = flight::FlightCore::create(params_);
    if (!core) throw std::runtime_error("flight core");
    // [bus] from the scenario; lockstepExecutive default false: real-time semantics on the simulated clock.
    fsw::ExecutiveOptions eo = fsw::executiveOptions(tables_.bus, setup_.lockstepExecutive);
    if (setup_.syncLossPeriods > 0) eo.syncLossPeriods = setup_.syncLossPeriods;
    if (setup_.syncStandbyPeriods > 0) eo.syncStandbyPeriods = setup_.syncStandbyPeriods;
    exec_ = std::make_unique<fsw::Executive>(std::move(*core), eo, nullptr);
    std::vector<p::CanFrame> out;
    exec_->boot(now_, out);
    sendFsw(out);
  }

  // The flight software process dies: its node goes quiet (frames addressed to it are lost).
  void killFsw() { exec_.reset(); }
  bool fswAlive() const { return exec_ != nullptr; }

  // A fresh plant (a restart of adcs-plantd): new session from t = 0 of its own scenario.
  void startPlant() {
    auto plant = plant::Plant::create(plantConfig_);
    if (!plant) throw std::runtime_error("plant");
    session_ = std::make_unique<d::PlantSession>(std::move(*plant), tables_, nullptr, false);
    std::vector<p::CanFrame> out;
    session_->boot(out);
    sendPlant(out);
    pump();
  }

  // One control cycle of the plant, with the flight software reacting on the same simulated clock.
  Step cycle() {
    Step st;
    st.k = session_->cycle();
    st.t_s = static_cast<double>(session_->t_ns()) * 1e-9;
    const std::uint64_t steppedBefore = exec_ ? exec_->cyclesStepped() : 0;
    const plant::Truth truth = session_->plant().truth();
    std::vector<p::CanFrame> out;
    session_->openCycle(out);
    sendPlant(out);
    pump();
    // The sensor deadline passes, then the rest of the period.
    advanceTo(cycleStart_ + static_cast<std::int64_t>(tables_.bus.sensorDeadline_s * 1e9) + 1'000'000);
    advanceTo(cycleStart_ + session_->period_ns() - 1'000'000);
    session_->closeCycle(out);
    sendPlant(out);
    pump();
    cycleStart_ += session_->period_ns();
    advanceTo(cycleStart_);
    st.stepped = exec_ && exec_->cyclesStepped() > steppedBefore;
    if (st.stepped) {
      const auto& o = exec_->core().outputs();
      st.mode = o.mode;
      st.sensorValidity = o.sensorValidity;
      st.enableMask = o.enableMask;
      // APE: rotation angle between true q_BI and the commanded q_TI (both scalar first, same convention).
      const double dot = std::abs(truth.q_BI[0] * o.q_TI.w + truth.q_BI[1] * o.q_TI.x + truth.q_BI[2] * o.q_TI.y +
                                  truth.q_BI[3] * o.q_TI.z);
      st.ape_deg = 2.0 * std::acos(std::min(1.0, dot)) * 180.0 / M_PI;
      st.estimator = o.estimatorState;
      if (o.estimatorState == flight::EstimatorState::Running) {
        const double dk = std::abs(truth.q_BI[0] * o.q_BI.w + truth.q_BI[1] * o.q_BI.x + truth.q_BI[2] * o.q_BI.y +
                                   truth.q_BI[3] * o.q_BI.z);
        st.ake_deg = 2.0 * std::acos(std::min(1.0, dk)) * 180.0 / M_PI;
      }
      st.dipole_Am2 = o.dipoleCommand_B_Am2.norm();
    }
    st.sunFraction = truth.sunFraction;
    st.rate_radps = truth.omega_BI_B_radps.norm();
    return st;
  }

  // Simulated time passes with the plant silent (killed or paused): only the flight software runs.
  void silence(std::int64_t duration_ns) {
    const std::int64_t end = now_ + duration_ns;
    while (now_ < end) advanceTo(std::min(end, now_ + 10'000'000));
    cycleStart_ = now_;
  }

  // Moves the clock forward in 10 ms steps, polling the flight software and delivering frames.
  void advanceTo(std::int64_t when) {
    while (now_ < when) {
      now_ = std::min(when, now_ + 10'000'000);
      std::vector<p::CanFrame> out;
      if (exec_) exec_->poll(now_, out);
      sendFsw(out);
      pump();
    }
  }

  // Delivers everything pending in both directions until the bus is quiet.
  void pump() {
    for (int round = 0; round < 64; ++round) {
      bool any = false;
      std::vector<p::CanFrame> out;
      fswBus_->service();
      plantBus_->service();
      while (auto r = fswBus_->receive(std::chrono::nanoseconds(0))) {
        if (!*r) break;
        any = true;
        if (exec_) exec_->onFrame((*r)->frame, now_, out);
      }
      sendFsw(out);
      while (auto r = plantBus_->receive(std::chrono::nanoseconds(0))) {
        if (!*r) break;
        any = true;
        session_->onFrame((*r)->frame, 0, out);
      }
      sendPlant(out);
      while (auto r = monitor_->receive(std::chrono::nanoseconds(0))) {
        if (!*r) break;
        onMonitor((*r)->frame);
      }
      if (!any) break;
    }
  }

  void sendPlant(std::vector<p::CanFrame>& out) {
    for (const auto& fr : out) (void)plantBus_->send(fr);
    out.clear();
  }
  void sendFsw(std::vector<p::CanFrame>& out) {
    for (const auto& fr : out) (void)fswBus_->send(fr);
    out.clear();
  }
  // A third node putting raw frames on the bus (malformed-input tests); they reach both processes.
  void inject(const p::CanFrame& fr) {
    (void)monitorSendOnly().send(fr);
    pump();
  }

  // What the monitor saw the flight software say.
  struct Seen {
    std::int64_t t_ns;
    p::CanFrame frame;
  };
  std::vector<Seen> fromFsw;
  std::function<bool(const p::CanFrame&)> keepFsw = [](const p::CanFrame& fr) {
    return fr.id == p::cob::kMtqCommand || (fr.id & 0x780u) == 0x080u || fr.id == 0x290 || fr.id == 0x710;
  };
  // Every battery frame the plant put on the bus, with the time it was seen.
  std::vector<Seen> battery;
  bool record = true;                                  // keep fromFsw / battery (off for soak runs)
  std::function<void(const p::CanFrame&)> onAnyFrame;  // every frame the monitor sees (soak digest)

  d::PlantSession& session() { return *session_; }
  fsw::Executive& exec() { return *exec_; }
  f::FaultyBus& plantBus() { return *plantBus_; }
  f::FaultyBus& fswBus() { return *fswBus_; }
  std::int64_t now() const { return now_; }
  const d::ScenarioTables& tables() const { return tables_; }
  t::BusCounters monitorCounters() const { return monitor_->counters(); }

 private:
  t::Bus& monitorSendOnly() {
    if (!injector_) injector_ = hub_->attach("injector");
    // The injector never reads: filter everything out so its queue stays empty.
    (void)injector_->setFilters({}, 0);
    return *injector_;
  }
  void onMonitor(const p::CanFrame& fr) {
    // Frames from the ADCS node (0x10) and the magnetorquer command; the monitor cannot tell the sender
    // apart otherwise, and only the ADCS sends these COB-IDs.
    const bool fromAdcs = !fr.error && !fr.extended && (fr.id == p::cob::kMtqCommand || (fr.id & 0x3Fu) == 0x10u);
    if (onAnyFrame) onAnyFrame(fr);
    if (!record) return;
    if (fromAdcs && keepFsw(fr)) fromFsw.push_back(Seen{now_, fr});
    if (!fr.error && !fr.extended && fr.id == 0x492) battery.push_back(Seen{now_, fr});
  }

  LoopSetup setup_;
  d::ScenarioTables tables_;
  plant::PlantConfig plantConfig_;
  flight::FlightParameters params_;
  std::shared_ptr<t::MemBusHub> hub_;
  std::unique_ptr<f::FaultyBus> plantBus_, fswBus_;
  std::unique_ptr<t::Bus> monitor_, injector_;
  std::unique_ptr<d::PlantSession> session_;
  std::unique_ptr<fsw::Executive> exec_;
  std::int64_t now_ = 1'000'000'000;  // simulated clock (ns); any origin works
  std::int64_t cycleStart_ = 1'000'000'000;
};

}  // namespace adcs::faults_test
