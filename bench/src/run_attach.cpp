#include "adcs/bench/run_attach.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

#include "adcs/bench/json_writer.hpp"
#include "adcs/bench/run_metrics.hpp"
#include "adcs/daemon/run_config.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/transport/candump_log.hpp"
#include "adcs/protocol/transport/open_bus.hpp"
#include "adcs/bench/host.hpp"
#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::bench {
namespace fs = std::filesystem;
namespace p = adcs::protocol;
namespace t = adcs::protocol::transport;

namespace {
std::atomic<int> gAttachSignal{0};
void onAttachSignal(int sig) { gAttachSignal.store(sig); }

// `auto` / `udp` for an attach mean the bus the processes chose by themselves: `auto` resolves as in
// every program (vcan0, else udp:47400), `udp` is the default block. The free-block search of a normal
// run would put the recorder on a bus of its own.
std::string attachBusUri(const std::string& uri) {
  if (uri == "auto") return t::toString(t::resolveAuto());
  if (uri == "udp") return fmt::format("udp:{}", t::kUdpDefaultPort);
  return uri;
}

std::string interfaceOf(const std::string& uri) {
  if (uri.rfind("socketcan:", 0) == 0) return uri.substr(10);
  return uri.substr(0, uri.find(':'));
}

std::optional<fs::file_time_type> mtimeOf(const fs::path& p) {
  std::error_code ec;
  const auto t0 = fs::last_write_time(p, ec);
  if (ec) return std::nullopt;
  return t0;
}

void copyIfThere(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (from.empty() || !fs::exists(from, ec)) return;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) std::fprintf(stderr, "adcs-bench: cannot copy %s: %s\n", from.c_str(), ec.message().c_str());
}

// truth.csv of a plant that may still be running (the attach was stopped by a signal): complete lines
// only, and only the rows up to the bus time the recording covers, so truth and bus.log span the same run.
bool copyTruth(const fs::path& from, const fs::path& to, double maxT_s) {
  std::ifstream in(from);
  std::ofstream out(to);
  if (!in || !out) return false;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // the last line had no newline: the plant is writing it right now
    if (!header) {
      char* end = nullptr;
      const double t_s = std::strtod(line.c_str(), &end);
      if (end == line.c_str() || t_s > maxT_s + 1e-6) break;
    }
    header = false;
    out << line << '\n';
  }
  return static_cast<bool>(out);
}

}  // namespace

int runAttached(const RunOptions& o) {
  auto tables = daemon::loadScenarioTables(o.scenario);
  if (!tables) {
    std::fprintf(stderr, "adcs-bench: %s\n", tables.error().message.c_str());
    return 2;
  }
  if (o.bus.rfind("mem", 0) == 0) {
    std::fprintf(stderr, "adcs-bench: --attach needs the processes' bus (socketcan:IFACE or udp:PORT), not '%s'\n",
                 o.bus.c_str());
    return 2;
  }
  if (!(o.idleTimeout_s > 0.0) || !(o.attachWait_s > 0.0)) {
    std::fprintf(stderr, "adcs-bench: --idle-timeout and --wait must be > 0\n");
    return 2;
  }
  const fs::path plantRun = o.plantRunDir;
  const fs::path truth = !o.truthPath.empty() ? fs::path(o.truthPath) : (plantRun.empty() ? fs::path() : plantRun / "truth.csv");
  const fs::path plantStats = plantRun.empty() ? fs::path() : plantRun / "plantd.json";
  const fs::path dir = o.outDir.empty() ? fs::path("runs") / (tables->run.name + "-attached") : fs::path(o.outDir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "adcs-bench: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  if (!plantRun.empty() && fs::equivalent(plantRun, dir, ec)) {
    std::fprintf(stderr, "adcs-bench: --out must not be the plant's run directory (its bus.log would be overwritten)\n");
    return 2;
  }
  for (const char* stale : {"metrics.json", "plantd.json", "fsw.json", "progress", "truth.csv", "bus.log", "attach.json"}) {
    fs::remove(dir / stale, ec);
  }
  // The scenario, self-contained as in a normal run (run_harness.hpp). The parameter file copied is the
  // scenario's; the processes were started by hand, so it is what adcs-fsw loaded only if it was given it.
  if (auto copy = writeRunScenarioCopy(o.scenario, dir); !copy) {
    std::fprintf(stderr, "adcs-bench: %s\n", copy.error().c_str());
    return 2;
  }

  const std::string uri = attachBusUri(o.bus);
  t::BusOptions bo;
  bo.log = [](t::LogLevel, std::string_view) {};  // the fallback is announced below, once
  bo.receiveBufferBytes = 4 << 20;                  // a lock-step run bursts ~14 frames per 100 us
  auto bus = t::openBus(uri, bo);
  if (!bus) {
    std::fprintf(stderr, "adcs-bench: %s\n", bus.error().message.c_str());
    return 2;
  }
  std::ofstream logFile(dir / "bus.log");
  if (!logFile) {
    std::fprintf(stderr, "adcs-bench: cannot write %s\n", (dir / "bus.log").c_str());
    return 2;
  }
  t::CandumpLogWriter writer(logFile);
  const std::string iface = interfaceOf(uri);

  struct sigaction sa {};
  sa.sa_handler = onAttachSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  gAttachSignal.store(0);

  if (!o.quiet) {
    std::fprintf(stderr, "adcs-bench: attached to %s (listening only), recording %s; stops on SIGINT, when %s "
                 "is written, or after %.1f s of bus silence\n", uri.c_str(), (dir / "bus.log").c_str(),
                 plantStats.empty() ? "(no --plant-run)" : plantStats.c_str(), o.idleTimeout_s);
  }
  const auto statsAtStart = plantStats.empty() ? std::nullopt : mtimeOf(plantStats);
  const double period_s = static_cast<double>(p::kControlPeriod_ns) * 1e-9;
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  const double t0 = monotonic_s();
  double firstSync = -1.0, lastFrame = t0, lastPrint = 0.0, lastFlush = t0, lastProgress = 0.0, lastStatCheck = 0.0;
  std::uint64_t frames = 0, syncs = 0;
  bool nmtStartSeen = false, fromStart = false;
  int mode = -1;
  std::string reason;
  int rc = 0;
  // Every received frame: into bus.log, and the few the recorder itself reads (NMT start, SYNC, mode).
  const auto record = [&](const t::ReceivedFrame& rf) {
    const auto& f = rf.frame;
    writer.write(rf.timestamp_ns, iface, f);
    ++frames;
    lastFrame = monotonic_s();
    if (!f.extended && f.id == 0x000) {
      if (auto msg = p::decode(f); msg && std::holds_alternative<p::NmtCommand>(*msg)) {
        if (std::get<p::NmtCommand>(*msg).command == p::NmtCommandSpecifier::Start) nmtStartSeen = true;
      }
    } else if (!f.extended && f.id == 0x080) {
      if (syncs == 0) {
        firstSync = lastFrame;
        auto msg = p::decode(f);
        const bool counterOne = msg && std::holds_alternative<p::Sync>(*msg) && std::get<p::Sync>(*msg).counter == 1;
        fromStart = nmtStartSeen || counterOne;
        if (!fromStart) {
          std::fprintf(stderr, "adcs-bench: warning: attached after the run started (first SYNC counter != 1, no NMT "
                       "start seen): bus-timed metrics will not line up with truth.csv\n");
        }
      }
      ++syncs;
    } else if (!f.extended && f.id == 0x290) {
      if (auto msg = p::decode(f); msg && std::holds_alternative<p::AdcsRateEstimate>(*msg)) {
        mode = static_cast<int>(std::get<p::AdcsRateEstimate>(*msg).mode);
      }
    }
  };
  while (true) {
    if (gAttachSignal.load() != 0) {
      reason = fmt::format("stopped by signal {}", gAttachSignal.load());
      break;
    }
    const double now = monotonic_s();
    if (syncs == 0 && now - t0 > o.attachWait_s) {
      reason = fmt::format("no SYNC on {} within {:.0f} s (are adcs-plantd and adcs-fsw running on this bus?)", uri,
                           o.attachWait_s);
      rc = 1;
      break;
    }
    if (syncs > 0 && now - lastFrame > o.idleTimeout_s) {
      reason = fmt::format("bus silent for {:.1f} s after the last frame (the plant's run ended or it died)", o.idleTimeout_s);
      break;
    }
    if (!plantStats.empty() && syncs > 0 && now - lastStatCheck > 0.05) {
      lastStatCheck = now;
      const auto m = mtimeOf(plantStats);
      if (m && (!statsAtStart || *m != *statsAtStart)) {
        // The plant writes its stats after its last cycle: take what is still queued (until 0.3 s of
        // silence), then stop.
        while (true) {
          auto rx = (*bus)->receive(std::chrono::milliseconds(300));
          if (!rx || !*rx) break;
          record(**rx);
        }
        reason = "the plant's run ended (plantd.json written)";
        break;
      }
    }
    auto rx = (*bus)->receive(std::chrono::milliseconds(50));
    if (!rx) {
      reason = fmt::format("bus error: {}", rx.error().message);
      rc = 1;
      break;
    }
    if (*rx) record(**rx);
    const double after = monotonic_s();
    if (after - lastFlush > 0.25) {
      logFile.flush();
      lastFlush = after;
    }
    const double sim = static_cast<double>(syncs) * period_s;
    if (after - lastProgress > 0.25) {
      lastProgress = after;
      std::ofstream pf(dir / "progress.tmp");
      pf << fmt::format("{:.1f} {:.1f} {:.3f} {}\n", sim, tables->run.duration_s, after - t0, mode);
      pf.close();
      fs::rename(dir / "progress.tmp", dir / "progress", ec);
    }
    if (tty && after - lastPrint > 0.5) {
      lastPrint = after;
      std::fprintf(stderr, "\r  attached: bus time %9.1f s   %9llu frames   mode %-10s", sim,
                   static_cast<unsigned long long>(frames), adcsModeName(mode));
      std::fflush(stderr);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  logFile.flush();
  logFile.close();
  const double wall = monotonic_s() - t0;
  const auto counters = (*bus)->counters();
  bus->reset();
  if (!o.quiet || rc != 0) std::fprintf(stderr, "adcs-bench: %s\n", reason.c_str());

  {
    const Json attach{{"bus", uri},
                      {"frames", frames},
                      {"syncs", syncs},
                      {"bus_received", counters.received},
                      {"bus_dropped", counters.dropped},
                      {"bus_errors", counters.errors},
                      {"from_start", fromStart},
                      {"wall_s", wall},
                      {"first_sync_after_s", firstSync < 0 ? -1.0 : firstSync - t0},
                      {"stopped", reason}};
    std::ofstream aj(dir / "attach.json");
    aj << dumpJson(attach) << "\n";
  }
  if (rc != 0) return rc;
  copyIfThere(plantStats, dir / "plantd.json");
  if (!plantRun.empty()) copyIfThere(plantRun / "fsw.json", dir / "fsw.json");
  if (truth.empty() || !fs::exists(truth, ec)) {
    std::fprintf(stderr, "adcs-bench: no truth.csv (%s): bus.log recorded, metrics.json not written (give --plant-run "
                 "DIR or --truth PATH)\n", truth.empty() ? "none given" : truth.c_str());
    return 0;
  }
  // Rows up to the recorded bus time (all of them when the plant's run ended before the attach did).
  if (!copyTruth(truth, dir / "truth.csv", static_cast<double>(syncs) * period_s)) {
    std::fprintf(stderr, "adcs-bench: cannot copy %s to %s\n", truth.c_str(), (dir / "truth.csv").c_str());
    return 1;
  }

  RunInfo info;
  info.scenario = tables->run.name;
  info.bus = uri;
  info.clock = "attached";  // the plant's pacing is its own; plantd.json (embedded) names it
  // The plant's own wall time when it wrote its stats; otherwise the recording's first to last SYNC.
  info.wallDuration_s = readJsonNumber((dir / "plantd.json").string(), "wall_time_s").value_or(firstSync < 0 ? wall : lastFrame - firstSync);
  info.simDuration_s = readJsonNumber((dir / "plantd.json").string(), "sim_time_s").value_or(static_cast<double>(syncs) * period_s);
  info.completed = reason.rfind("stopped by signal", 0) != 0;
  info.failure = info.completed ? "" : reason;
  auto metrics = writeRunMetrics(dir.string(), *tables, info);
  if (!metrics) {
    std::fprintf(stderr, "adcs-bench: metrics: %s\n", metrics.error().c_str());
    return 1;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "adcs-bench: recorded %llu frames, %llu SYNCs (%llu dropped by the receiver); %.1f s simulated; "
                 "metrics %s\n", static_cast<unsigned long long>(frames), static_cast<unsigned long long>(syncs),
                 static_cast<unsigned long long>(counters.dropped), metrics->simDuration_s, (dir / "metrics.json").c_str());
  }
  return 0;
}

}  // namespace adcs::bench
