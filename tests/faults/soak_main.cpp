// faults_soak: the long lock-step run of issue 8 ("Soak and load") on the deterministic closed loop of
// fault_loop.hpp (plant session + flight executive, simulated clock, optional bus faults). Prints one
// JSON object: cycles, resident memory after the first simulated hour and at the end, the counters, and
// an FNV-1a digest of every frame on the bus, so scripts/soak.sh can check memory growth, counter
// sanity and that a rerun with the same seed is identical.
//   faults_soak [--hours H] [--scenario FILE] [--fault SPEC]... [--fault-seed N]
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

#include "fault_loop.hpp"

namespace {
using namespace adcs::faults_test;

long rssKiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

int usage(const char* why) {
  std::fprintf(stderr, "faults_soak: %s\nusage: faults_soak [--hours H] [--scenario FILE] [--fault SPEC]... [--fault-seed N]\n", why);
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  double hours = 24.0;
  std::string scenario = kScenarios + "/jnanam-detumble.toml";
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool hasValue = i + 1 < argc;
    if (a == "--hours" && hasValue) {
      hours = std::atof(argv[++i]);
    } else if (a == "--scenario" && hasValue) {
      scenario = argv[++i];
    } else if (a == "--fault" && hasValue) {
      specs.emplace_back(argv[++i]);
    } else if (a == "--fault-seed" && hasValue) {
      specs.emplace_back(std::string("seed=") + argv[++i]);
    } else {
      return usage(("bad argument " + a).c_str());
    }
  }
  if (!(hours > 1.0)) return usage("--hours must be > 1 (the memory baseline is taken after the first hour)");
  f::FaultPlan plan;
  if (auto r = f::applyFaultSpecs(plan, specs); !r) return usage(r.error().message.c_str());

  LoopSetup s = makeSetup(scenario, hours * 3600.0);
  s.plantFaults = plan;
  try {
    FaultLoop loop(s);
    loop.record = false;
    std::uint64_t digest = 0xcbf29ce484222325ull, frames = 0;
    const auto mix = [&](std::uint8_t b) { digest = (digest ^ b) * 0x100000001b3ull; };
    loop.onAnyFrame = [&](const p::CanFrame& fr) {
      ++frames;
      for (int k = 0; k < 4; ++k) mix(static_cast<std::uint8_t>(fr.id >> (8 * k)));
      mix(fr.dlc);
      for (std::size_t k = 0; k < 8; ++k) mix(fr.data[k]);
    };
    const std::uint64_t hour = static_cast<std::uint64_t>(std::llround(3600.0 * 1e9 / static_cast<double>(loop.session().period_ns())));
    long rssHour1 = 0, rssMax = 0;
    std::uint64_t stepped = 0;
    while (!loop.session().finished()) {
      if (loop.cycle().stepped) ++stepped;
      const std::uint64_t k = loop.session().cycle();
      if (k % 6000 == 0) rssMax = std::max(rssMax, rssKiB());
      if (k == hour) rssHour1 = rssKiB();
    }
    const long rssEnd = rssKiB();
    const auto& nc = loop.session().nodeCounters();
    const auto& sc = loop.session().counters();
    const auto& ec = loop.exec().counters();
    const auto& cc = loop.exec().cycleCounters();
    std::printf(
        "{\"scenario\":\"%s\",\"sim_hours\":%.3f,\"cycles\":%llu,\"fsw_cycles_stepped\":%llu,\"frames\":%llu,"
        "\"digest\":\"%016llx\",\"rss_hour1_kib\":%ld,\"rss_end_kib\":%ld,\"rss_max_kib\":%ld,"
        "\"rss_growth_after_hour1\":%.5f,\"commands_applied\":%llu,\"command_timeouts\":%llu,"
        "\"plant_decode_errors\":%llu,\"fsw_decode_errors\":%llu,\"fsw_sync_errors\":%llu,\"fsw_sync_losses\":%llu,"
        "\"fsw_deadline_closed\":%llu,\"fsw_overruns\":%llu,\"fsw_stale_pdos\":%llu,\"fsw_emcy\":%llu,"
        "\"faults_injected\":%llu,\"final_rate_rad_s\":%.9f}\n",
        scenario.c_str(), hours, static_cast<unsigned long long>(nc.cycles), static_cast<unsigned long long>(stepped),
        static_cast<unsigned long long>(frames), static_cast<unsigned long long>(digest), rssHour1, rssEnd, rssMax,
        rssHour1 > 0 ? static_cast<double>(rssEnd - rssHour1) / static_cast<double>(rssHour1) : 0.0,
        static_cast<unsigned long long>(nc.commandsApplied), static_cast<unsigned long long>(nc.commandTimeouts),
        static_cast<unsigned long long>(sc.decodeErrors), static_cast<unsigned long long>(ec.decodeErrors),
        static_cast<unsigned long long>(ec.syncErrors), static_cast<unsigned long long>(ec.syncLosses),
        static_cast<unsigned long long>(cc.deadlineClosed), static_cast<unsigned long long>(cc.overrun),
        static_cast<unsigned long long>(cc.stalePdos), static_cast<unsigned long long>(ec.emcySent),
        static_cast<unsigned long long>(loop.plantBus().faultCounters().matched),
        loop.session().plant().truth().omega_BI_B_radps.norm());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faults_soak: %s\n", e.what());
    return 1;
  }
  return 0;
}
