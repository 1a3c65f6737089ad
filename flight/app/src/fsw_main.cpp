// adcs-fsw: the flight software process (issue 6). The SYNC-driven executive around flight/core on the
// bus. docs/running.md describes the options.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <span>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <spdlog/spdlog.h>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "adcs/flight/flight_core.hpp"
#include "adcs/fsw/executive.hpp"
#include "adcs/fsw/param_file.hpp"
#include "adcs/protocol/process_bus.hpp"

namespace {
namespace p = adcs::protocol;
namespace f = adcs::flight;
namespace w = adcs::fsw;

std::atomic<bool> gStop{false};
void onSignal(int) { gStop.store(true); }

constexpr int kExitUsage = 2;
constexpr int kExitBus = 3;

std::int64_t monotonicNow_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// One aid source's summary (docs/flight.md "Aid-source status"): updates tried, rejected, and the mean
// and largest test ratio (NIS / estimator.gateChi2); the mean is null before the first update.
std::string aidSourceJson(const f::AidSourceSummary& a) {
  const std::string mean = a.tested > 0 ? fmt::format("{:.6g}", a.testRatioSum / static_cast<double>(a.tested)) : "null";
  return fmt::format(R"({{"tested": {}, "rejected": {}, "test_ratio_mean": {}, "test_ratio_max": {:.6g}}})", a.tested,
                     a.rejected, mean, a.testRatioMax);
}

void writeStats(const std::string& path, const w::Executive& e, const adcs::protocol::ProcessBus& bus, double wall_s) {
  if (path.empty()) return;
  std::ofstream out(path);
  const auto& cc = e.cycleCounters();
  const auto& c = e.counters();
  const auto bc = bus.counters();
  const auto& fc = e.core().outputs().faults;
  out << "{\n";
  out << fmt::format("  \"wall_time_s\": {:.3f},\n", wall_s);
  out << fmt::format("  \"cycles_stepped\": {},\n", cc.cycles);
  out << fmt::format("  \"cycles_complete\": {},\n", cc.complete);
  out << fmt::format("  \"deadline_misses\": {},\n", cc.deadlineClosed);
  out << fmt::format("  \"overruns\": {},\n", cc.overrun);
  out << fmt::format("  \"stale_pdos\": {},\n", cc.stalePdos);
  out << fmt::format("  \"duplicate_pdos\": {},\n", cc.duplicatePdos);
  out << fmt::format("  \"frames_received\": {},\n", c.framesReceived);
  out << fmt::format("  \"decode_errors\": {},\n", c.decodeErrors);
  out << fmt::format("  \"sync_errors\": {},\n", c.syncErrors);
  out << fmt::format("  \"sync_silences\": {},\n", c.syncSilences);
  out << fmt::format("  \"sync_losses\": {},\n", c.syncLosses);
  out << fmt::format("  \"sync_resyncs\": {},\n", c.syncResyncs);
  out << fmt::format("  \"time_after_lost_sync\": {},\n", c.timeAfterLostSync);
  out << fmt::format("  \"sensor_heartbeat_losses\": {},\n", c.sensorHeartbeatLosses);
  out << fmt::format("  \"emcy_sent\": {},\n", c.emcySent);
  out << fmt::format("  \"mode_changes\": {},\n", c.modeChanges);
  out << fmt::format("  \"estimator_resets\": {},\n", fc.estimatorResets);
  out << fmt::format("  \"mag_gated\": {},\n", fc.magGated);
  out << fmt::format("  \"sun_gated\": {},\n", fc.sunGated);
  out << fmt::format("  \"sun_fov_edge_skips\": {},\n", fc.sunFovEdgeSkips);
  out << fmt::format("  \"sun_wahba_skips\": {},\n", fc.sunWahbaSkips);
  out << fmt::format("  \"dipole_saturated_cycles\": {},\n", fc.dipoleSaturatedCycles);
  // The magnetic LQR (docs/flight.md "Magnetic LQR"): Nominal cycles without a gain table or above its
  // rate limit (both on rate damping), tables computed, sweeps abandoned for want of a prediction.
  out << fmt::format("  \"lqr_fallback_cycles\": {},\n", fc.lqrFallbackCycles);
  out << fmt::format("  \"lqr_rate_limit_cycles\": {},\n", fc.lqrRateLimitCycles);
  out << fmt::format("  \"lqr_sweeps\": {},\n", fc.lqrSweeps);
  out << fmt::format("  \"lqr_prediction_failures\": {},\n", fc.lqrPredictionFailures);
  const auto& o = e.core().outputs();
  out << fmt::format("  \"aid_sources\": {{\"magnetometer\": {}, \"sun\": {}}},\n", aidSourceJson(o.magAidSummary),
                     aidSourceJson(o.sunAidSummary));
  out << fmt::format("  \"bus_sent\": {},\n", bc.sent);
  out << fmt::format("  \"bus_received\": {},\n", bc.received);
  out << fmt::format("  \"bus_dropped\": {},\n", bc.dropped);
  out << fmt::format("  \"bus_errors\": {},\n", bc.errors);
  // SocketCAN bus-off handling (docs/transports.md "Bus-off"); zero on the other transports.
  out << fmt::format("  \"bus_off_events\": {},\n", bc.busOff);
  out << fmt::format("  \"bus_off_restarts_requested\": {},\n", bc.restartsRequested);
  out << fmt::format("  \"bus_off_restarts_failed\": {},\n", bc.restartsFailed);
  out << fmt::format("  \"bus_off_restarted\": {}\n", bc.restarted);
  out << "}\n";
}
}  // namespace

int main(int argc, char** argv) {
  std::string busUri = "auto";
  std::string clock = "lockstep";
  std::vector<std::string> paramFiles;
  std::vector<std::string> params;
  std::string statsPath;
  std::vector<std::string> faultSpecs;  // --fault (docs/reliability.md)
  std::string faultLogPath;
  std::string logLevel = "info";
  double sensorDeadline_s = 0.05;
  int syncLossPeriods = 3;
  int syncStandbyPeriods = 10;
  double lockstepSyncLoss_s = 10.0;
  double lockstepSensorDeadline_s = 0.5;
  double heartbeatTimeout_s = 3.0;
  std::int64_t spin_us = 0;
  CLI::App app{"adcs-fsw: the ADCS flight software of adcs-hil as a CANopen node (ID 0x10). SYNC-driven: every "
               "SYNC opens a control cycle, the sensor PDOs are collected, flight/core steps, the magnetorquer "
               "command echoes the SYNC counter."};
  app.add_option("--bus", busUri, "bus URI: socketcan:IFACE, udp:PORT, mem:NAME or auto")->capture_default_str();
  app.add_option("--clock", clock, "the plant's pacing (sets the watchdogs): realtime, scaled:K or lockstep")
      ->capture_default_str();
  app.add_option("--params", paramFiles, "flight parameter file(s) (config/flight/*.toml), applied in order");
  app.add_option("--param", params, "one parameter override name=value (after the files)");
  app.add_option("--stats", statsPath, "write the counters here (JSON) at exit");
  app.add_option("--fault", faultSpecs, "inject a bus fault, KIND[:key=value,...], repeatable (docs/reliability.md)");
  app.add_option("--fault-log", faultLogPath, "record every injected fault here (CSV)");
  app.add_option("--sensor-deadline", sensorDeadline_s, "real time: step at the latest this long after SYNC [s]")
      ->capture_default_str();
  app.add_option("--sync-loss-periods", syncLossPeriods, "SYNC watchdog stage 1: magnetorquers off after this many "
                 "silent control periods")->capture_default_str();
  app.add_option("--sync-standby-periods", syncStandbyPeriods, "SYNC watchdog stage 2: EMCY and Stand-by after this "
                 "many silent control periods (>= --sync-loss-periods)")->capture_default_str();
  app.add_option("--lockstep-sensor-deadline", lockstepSensorDeadline_s, "lock-step: step without a PDO still "
                 "missing this long after SYNC [s wall]; keep it below the plant's lockstep_timeout_s")
      ->capture_default_str();
  app.add_option("--lockstep-sync-loss", lockstepSyncLoss_s, "lock-step: relaxed SYNC watchdog [s wall]")
      ->capture_default_str();
  app.add_option("--heartbeat-timeout", heartbeatTimeout_s, "sensor-node heartbeat consumer time [s bus]")
      ->capture_default_str();
  app.add_option("--spin-us", spin_us, "lock-step: poll this long without sleeping before blocking [us]")
      ->capture_default_str();
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "adcs-fsw: %s (see --help)\n", e.what());
    return kExitUsage;
  }
  spdlog::set_pattern("%H:%M:%S.%e fsw %l: %v");
  spdlog::set_level(spdlog::level::from_str(logLevel));
  spdlog::flush_on(spdlog::level::info);  // the log survives a SIGKILL; the harness shows its tail

  w::ExecutiveOptions eo;
  if (clock == "lockstep") {
    eo.lockstep = true;
  } else if (clock == "realtime") {
    eo.scale = 1.0;
  } else if (clock.rfind("scaled:", 0) == 0) {
    try {
      eo.scale = std::stod(clock.substr(7));
    } catch (...) {
      eo.scale = 0.0;
    }
    if (!(eo.scale > 0.0)) {
      std::fprintf(stderr, "adcs-fsw: bad clock '%s': expected realtime, scaled:K or lockstep\n", clock.c_str());
      return kExitUsage;
    }
  } else {
    std::fprintf(stderr, "adcs-fsw: bad clock '%s': expected realtime, scaled:K or lockstep\n", clock.c_str());
    return kExitUsage;
  }
  if (!(sensorDeadline_s > 0.0 && sensorDeadline_s <= 0.1) || syncLossPeriods < 2 ||
      syncStandbyPeriods < syncLossPeriods || !(lockstepSyncLoss_s > 0.0) ||
      !(lockstepSensorDeadline_s > 0.0 && lockstepSensorDeadline_s <= 60.0) ||
      !(heartbeatTimeout_s > 0.0)) {
    std::fprintf(stderr, "adcs-fsw: watchdog options out of range (see --help)\n");
    return kExitUsage;
  }
  eo.sensorDeadline_ns = static_cast<std::int64_t>(sensorDeadline_s * 1e9);
  eo.syncLossPeriods = syncLossPeriods;
  eo.syncStandbyPeriods = syncStandbyPeriods;
  eo.lockstepDeadline_ns = static_cast<std::int64_t>(lockstepSensorDeadline_s * 1e9);
  eo.lockstepSyncLoss_ns = static_cast<std::int64_t>(lockstepSyncLoss_s * 1e9);
  eo.heartbeatTimeout_ns = static_cast<std::int64_t>(heartbeatTimeout_s * 1e9);

  f::FlightParameters fp;
  for (const auto& file : paramFiles) {
    if (auto r = w::applyParameterFile(fp, file); !r) {
      std::fprintf(stderr, "adcs-fsw: %s\n", r.error().c_str());
      return kExitUsage;
    }
  }
  for (const auto& a : params) {
    if (auto r = w::applyParameterAssignment(fp, a); !r) {
      std::fprintf(stderr, "adcs-fsw: %s\n", r.error().c_str());
      return kExitUsage;
    }
  }
  auto core = f::FlightCore::create(fp);
  if (!core) {
    std::fprintf(stderr, "adcs-fsw: flight parameters: %s\n", w::describe(core.error()).c_str());
    return kExitUsage;
  }
  auto bus = adcs::protocol::ProcessBus::open("fsw", busUri, nullptr, faultSpecs, faultLogPath);
  if (!bus) {
    std::fprintf(stderr, "adcs-fsw: %s\n", bus.error().c_str());
    return kExitBus;
  }
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  w::Executive exec(std::move(*core), eo, [](int level, const std::string& text) {
    if (level == 0) spdlog::info("{}", text);
    else if (level == 1) spdlog::warn("{}", text);
    else spdlog::error("{}", text);
  });
  spdlog::info("ADCS node 0x10 on {}; clock {}", bus->description(), clock);
  std::vector<p::CanFrame> out;
  out.reserve(64);
  const std::int64_t start = monotonicNow_ns();
  exec.boot(start, out);
  int rc = 0;
  const auto flush = [&]() -> bool {
    // The cycle's frames in one batch (one sendmmsg on the UDP fallback); a failed one is logged.
    bus->sendAll(out, [](const p::CanFrame& f, const std::string& error) { spdlog::error("send 0x{:03X}: {}", f.id, error); });
    out.clear();
    return true;
  };
  flush();
  while (!gStop.load()) {
    const std::int64_t now = monotonicNow_ns();
    const std::int64_t wait = exec.wakeup(now) - now;
    auto rx = bus->receiveSpin(std::max<std::int64_t>(wait, 0), eo.lockstep ? spin_us * 1000 : 0);
    if (!rx) {
      spdlog::error("receive: {}", rx.error());
      rc = kExitBus;
      break;
    }
    const std::int64_t t = monotonicNow_ns();
    if (*rx) exec.onFrame(**rx, t, out);
    exec.poll(t, out);
    if (!out.empty()) flush();
  }
  const double wall = static_cast<double>(monotonicNow_ns() - start) * 1e-9;
  writeStats(statsPath, exec, *bus, wall);
  spdlog::info("stopped after {} cycles ({:.1f} s wall); {} deadline misses, {} SYNC losses",
               exec.cycleCounters().cycles, wall, exec.cycleCounters().deadlineClosed, exec.counters().syncLosses);
  return rc;
}
