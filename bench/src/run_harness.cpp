#include "adcs/bench/run_harness.hpp"

#include "adcs/bench/host.hpp"

#include <arpa/inet.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <netinet/in.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include "adcs/bench/child_process.hpp"
#include "adcs/bench/run_attach.hpp"
#include "adcs/bench/run_metrics.hpp"
#include "adcs/daemon/run_config.hpp"
#include "adcs/protocol/transport/open_bus.hpp"
#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::bench {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
std::atomic<int> gSignal{0};
void onSignal(int sig) { gSignal.store(sig); }

const char* modeName(int code) {
  switch (code) {
    case 0: return "Stand-by";
    case 1: return "Detumbling";
    case 2: return "Nominal";
    case 3: return "Safe";
    default: return "-";
  }
}

struct Progress {
  double sim = 0, total = 0, wall = 0;
  int mode = -1;
};
std::optional<Progress> readProgress(const fs::path& p) {
  std::ifstream in(p);
  Progress g;
  if (!(in >> g.sim >> g.total >> g.wall >> g.mode)) return std::nullopt;
  return g;
}

void printTail(const ChildProcess& c) {
  std::fprintf(stderr, "adcs-bench: last lines of %s (%s):\n", c.name().c_str(), c.logPath().c_str());
  for (const auto& l : c.lastLogLines(12)) std::fprintf(stderr, "  | %s\n", l.c_str());
}
}  // namespace

std::string resolveRunBus(const std::string& uri, std::string& note) {
  namespace t = adcs::protocol::transport;
  if (uri != "auto" && uri != "udp") return uri;
  if (uri == "auto") {
    const t::BusUri resolved = t::resolveAuto();
    if (std::holds_alternative<t::SocketCanUri>(resolved)) {
      note = fmt::format("bus auto -> {} (real SocketCAN)", t::toString(resolved));
      return t::toString(resolved);
    }
  }
  // A free block of 16 UDP ports, so concurrent runs never share a bus: the search starts at a block
  // chosen by the process ID (two harnesses started together rarely probe the same block first) and
  // skips the default block that `auto` in the other programs uses.
  const int first = static_cast<int>(::getpid() % 60);
  for (int i = 0; i < 60; ++i) {
    const int block = 1 + (first + i) % 60;
    const auto base = static_cast<std::uint16_t>(t::kUdpDefaultPort + 16 * block);
    if (udpBlockFree(base)) {
      note = fmt::format("bus {} -> udp:{} (no vcan0 on this host: UDP loopback fallback on 127.0.0.1)", uri, base);
      return fmt::format("udp:{}", base);
    }
  }
  note = "no free UDP port block found; using udp:47400";
  return "udp:47400";
}

int runScenario(const RunOptions& o) {
  if (o.attach) return runAttached(o);  // record running processes (run_attach.cpp)
  auto tables = daemon::loadScenarioTables(o.scenario);
  if (!tables) {
    std::fprintf(stderr, "adcs-bench: %s\n", tables.error().message.c_str());
    return 2;
  }
  if (o.duration_s) {
    if (!(*o.duration_s > 0.0)) {
      std::fprintf(stderr, "adcs-bench: --duration must be > 0\n");
      return 2;
    }
    tables->run.duration_s = *o.duration_s;
  }
  if (o.clock != "realtime" && o.clock != "lockstep" && o.clock.rfind("scaled:", 0) != 0) {
    std::fprintf(stderr, "adcs-bench: bad clock '%s': expected realtime, scaled:K or lockstep\n", o.clock.c_str());
    return 2;
  }
  if (o.bus.rfind("mem:", 0) == 0 || o.bus == "mem") {
    std::fprintf(stderr, "adcs-bench: bus '%s': an in-memory bus lives inside one process; a run needs "
                 "socketcan:IFACE, udp[:PORT] or auto\n", o.bus.c_str());
    return 2;
  }
  const fs::path self = selfExecutable("");
  const std::string binDir = self.empty() ? std::string(".") : self.parent_path().string();  // next to adcs-bench
  const std::string plantd = o.plantdPath.empty() ? binDir + "/adcs-plantd" : o.plantdPath;
  const std::string fsw = o.fswPath.empty() ? binDir + "/adcs-fsw" : o.fswPath;
  for (const auto& exe : {plantd, fsw}) {
    if (::access(exe.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "adcs-bench: %s is not an executable (build the project first)\n", exe.c_str());
      return 2;
    }
  }
  const fs::path dir = o.outDir.empty() ? fs::path("runs") / (tables->run.name + "-" + utcStamp()) : fs::path(o.outDir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "adcs-bench: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  for (const char* stale : {"metrics.json", "plantd.json", "fsw.json", "progress", "truth.csv", "bus.log", "faults-plantd.csv"}) {
    fs::remove(dir / stale, ec);
  }
  // The scenario as run. Relative paths inside it (spacecraft file, flight parameters) were resolved
  // against its original directory; the copy is the record, the original is what the children read.
  fs::copy_file(o.scenario, dir / "scenario.toml", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::fprintf(stderr, "adcs-bench: cannot copy %s: %s\n", o.scenario.c_str(), ec.message().c_str());
    return 2;
  }
  std::string note;
  const std::string bus = resolveRunBus(o.bus, note);
  if (!note.empty() && !o.quiet) std::fprintf(stderr, "adcs-bench: %s\n", note.c_str());

  // Flight parameters of the scenario: [flight] parameters_file (relative to the scenario) + overrides.
  std::vector<std::string> fswArgs{fsw, "--bus", bus, "--clock", o.clock, "--stats", (dir / "fsw.json").string()};
  if (!tables->flight.parametersFile.empty()) {
    fs::path pf = tables->flight.parametersFile;
    if (pf.is_relative()) pf = fs::path(o.scenario).parent_path() / pf;
    fswArgs.insert(fswArgs.end(), {"--params", pf.string()});
  }
  for (const auto& [name, value] : tables->flight.parameters) {
    fswArgs.insert(fswArgs.end(), {"--param", fmt::format("{}={:.17g}", name, value)});
  }
  fswArgs.insert(fswArgs.end(), {"--sensor-deadline", fmt::format("{}", tables->bus.sensorDeadline_s),
                                 "--sync-loss-periods", fmt::format("{}", tables->bus.syncLossPeriods),
                                 "--sync-standby-periods", fmt::format("{}", tables->bus.syncStandbyPeriods),
                                 "--lockstep-sensor-deadline", fmt::format("{}", tables->bus.lockstepSensorDeadline_s),
                                 "--lockstep-sync-loss", fmt::format("{}", tables->bus.lockstepSyncLoss_s),
                                 "--heartbeat-timeout", fmt::format("{}", tables->bus.heartbeatTimeout_s)});
  fswArgs.insert(fswArgs.end(), o.fswArgs.begin(), o.fswArgs.end());
  std::vector<std::string> plantdArgs{plantd,      o.scenario, "--bus",     bus,
                                      "--clock",   o.clock,    "--truth",   (dir / "truth.csv").string(),
                                      "--bus-log", (dir / "bus.log").string(), "--stats", (dir / "plantd.json").string(),
                                      "--progress", (dir / "progress").string(),
                                      // written only when the scenario's [bus_faults] injects faults
                                      "--fault-log", (dir / "faults-plantd.csv").string()};
  if (o.duration_s) plantdArgs.insert(plantdArgs.end(), {"--duration", fmt::format("{:.17g}", *o.duration_s)});
  // Real time: the plant asks for SCHED_FIFO and mlockall by default (issue 6: zero deadline misses over
  // 10^4 cycles). Both are best-effort: without CAP_SYS_NICE / CAP_IPC_LOCK the plant says so in its log
  // and plantd.json (sched_fifo, mlockall) and runs on the normal scheduler. docs/performance.md "Timing".
  if (o.clock == "realtime") plantdArgs.insert(plantdArgs.end(), {"--fifo", "--mlock"});
  plantdArgs.insert(plantdArgs.end(), o.plantdArgs.begin(), o.plantdArgs.end());

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  gSignal.store(0);

  const double t0 = monotonic_s();
  // The plant first (it waits for the ADCS heartbeat), then the flight software.
  auto plant = ChildProcess::spawn("adcs-plantd", plantdArgs, (dir / "plantd.log").string());
  if (!plant) {
    std::fprintf(stderr, "adcs-bench: %s\n", plant.error().c_str());
    return 1;
  }
  std::this_thread::sleep_for(50ms);
  auto flight = ChildProcess::spawn("adcs-fsw", fswArgs, (dir / "fsw.log").string());
  if (!flight) {
    std::fprintf(stderr, "adcs-bench: %s\n", flight.error().c_str());
    plant->stop(5000ms);
    return 1;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "adcs-bench: running %s (%s, clock %s), run directory %s\n", tables->run.name.c_str(),
                 bus.c_str(), o.clock.c_str(), dir.c_str());
  }
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  const auto grace = std::chrono::milliseconds(static_cast<long>(o.childGrace_s * 1000));
  std::string failure;
  bool interrupted = false;
  double lastPrint = 0.0;
  while (true) {
    if (gSignal.load() != 0) {
      interrupted = true;
      failure = fmt::format("interrupted by signal {}", gSignal.load());
      break;
    }
    if (auto st = plant->poll()) {
      if (!st->success()) failure = fmt::format("adcs-plantd failed ({})", st->describe());
      break;
    }
    if (auto st = flight->poll()) {
      failure = fmt::format("adcs-fsw died during the run ({})", st->describe());
      break;
    }
    const double now = monotonic_s();
    if (tty && now - lastPrint > 0.5) {
      lastPrint = now;
      if (auto g = readProgress(dir / "progress")) {
        std::fprintf(stderr, "\r  sim %9.1f / %.0f s   %7.0fx real time   mode %-10s", g->sim, g->total,
                     g->wall > 0 ? g->sim / g->wall : 0.0, modeName(g->mode));
        std::fflush(stderr);
      }
    }
    std::this_thread::sleep_for(20ms);
  }
  if (tty) std::fprintf(stderr, "\n");
  // Stop order: the plant first (it flushes truth.csv and bus.log on SIGTERM), then the flight software.
  const ExitStatus plantStatus = plant->stop(grace);
  const ExitStatus flightStatus = flight->stop(grace);
  const double wall = monotonic_s() - t0;
  if (!failure.empty() && !interrupted) {
    std::fprintf(stderr, "adcs-bench: %s\n", failure.c_str());
    if (failure.rfind("adcs-plantd", 0) == 0) printTail(*plant);
    if (failure.rfind("adcs-fsw", 0) == 0) {
      printTail(*flight);
      printTail(*plant);
    }
  }
  (void)plantStatus;
  (void)flightStatus;

  RunInfo info;
  info.scenario = tables->run.name;
  info.bus = bus;
  info.clock = o.clock;
  info.wallDuration_s = wall;
  info.completed = failure.empty();
  info.failure = failure;
  // The wall time of the run proper is the plant's (it excludes process start-up and the ADCS wait).
  {
    std::ifstream ps(dir / "plantd.json");
    std::string text;
    for (std::string line; std::getline(ps, line);) text += line + "\n";
    const auto pos = text.find("\"wall_time_s\": ");
    if (pos != std::string::npos) info.wallDuration_s = std::atof(text.c_str() + pos + 15);
    const auto sp = text.find("\"sim_time_s\": ");
    if (sp != std::string::npos) info.simDuration_s = std::atof(text.c_str() + sp + 14);
  }
  auto metrics = writeRunMetrics(dir.string(), *tables, info);
  if (!metrics) {
    std::fprintf(stderr, "adcs-bench: metrics: %s\n", metrics.error().c_str());
    return failure.empty() ? 1 : (interrupted ? 130 : 1);
  }
  if (!o.quiet) {
    const auto& m = metrics->metrics;
    const auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.1f} s", *v) : std::string("never"); };
    std::fprintf(stderr, "adcs-bench: %s: %.1f s simulated in %.2f s (%.0fx real time)\n",
                 failure.empty() ? "run complete" : (interrupted ? "run interrupted" : "run FAILED"), metrics->simDuration_s, info.wallDuration_s,
                 metrics->realtimeFactor);
    // An empty evaluation window (e.g. Nominal never reached) has no mean: say so instead of printing 0.
    const auto deg = [](std::size_t n, double v) { return n ? fmt::format("{:.3f} deg", v) : std::string("n/a (no samples)"); };
    std::fprintf(stderr, "adcs-bench: detumble end %s, first Nominal %s; APE mean sunlit %s, eclipse %s; "
                 "AKE mean sunlit %s, eclipse %s\n",
                 opt(m.detumbleEnd_s).c_str(), opt(m.nominalEntry_s).c_str(), deg(m.sunlit.samples, m.sunlit.apeMean_deg).c_str(),
                 deg(m.eclipse.samples, m.eclipse.apeMean_deg).c_str(), deg(m.sunlit.akeSamples, m.sunlit.akeMean_deg).c_str(),
                 deg(m.eclipse.akeSamples, m.eclipse.akeMean_deg).c_str());
    std::fprintf(stderr, "adcs-bench: run directory %s, metrics %s\n", dir.c_str(), (dir / "metrics.json").c_str());
  }
  if (interrupted) return 130;
  return failure.empty() ? 0 : 1;
}

}  // namespace adcs::bench
