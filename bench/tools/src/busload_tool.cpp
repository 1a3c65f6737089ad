// `adcs-bench busload --log FILE | --bus URI --bitrate B`: per-ID rate and bus load (nominal, exact and
// worst-case bit stuffing) of a recorded bus.log or of a live bus.
#include <chrono>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>

#include "adcs/bench/tools/busload.hpp"
#include "adcs/bench/tools/tool_registry.hpp"
#include "adcs/protocol/transport/candump_log.hpp"
#include "adcs/protocol/transport/open_bus.hpp"

namespace adcs::bench::tools {
namespace tr = adcs::protocol::transport;

namespace {
struct BusloadOptions {
  std::string log;
  std::string bus;
  double bitrate = 1'000'000.0;
  double duration_s = 10.0;
  bool json = false;
  double limit = 0.0;
};

int runBusload(const BusloadOptions& o) {
  if (o.log.empty() == o.bus.empty()) {
    std::fprintf(stderr, "adcs-bench busload: give exactly one of --log FILE or --bus URI\n");
    return 2;
  }
  BusLoadMeter meter;
  double duration = 0.0;
  if (!o.log.empty()) {
    std::ifstream in(o.log);
    if (!in) {
      std::fprintf(stderr, "adcs-bench busload: cannot read %s\n", o.log.c_str());
      return 2;
    }
    tr::CandumpLogReader reader(in);
    while (auto rec = reader.next()) {
      if (!*rec) {
        std::fprintf(stderr, "adcs-bench busload: %s:%zu: %s\n", o.log.c_str(), rec->error().lineNumber,
                     rec->error().message.c_str());
        return 1;
      }
      meter.add((*rec)->frame, (*rec)->timestamp_ns);
    }
  } else {
    auto bus = tr::openBus(o.bus);
    if (!bus) {
      std::fprintf(stderr, "adcs-bench busload: cannot open %s: %s\n", o.bus.c_str(), bus.error().message.c_str());
      return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    const auto stop = start + std::chrono::duration<double>(o.duration_s);
    while (true) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= stop) break;
      auto f = (*bus)->receive(std::chrono::duration_cast<std::chrono::nanoseconds>(stop - now));
      if (!f) {
        std::fprintf(stderr, "adcs-bench busload: receive: %s\n", f.error().message.c_str());
        return 1;
      }
      if (*f) meter.add((*f)->frame, (*f)->timestamp_ns);
    }
    duration = o.duration_s;  // the capture time, not the span of the frames seen
  }
  const auto r = meter.report(o.bitrate, duration);
  std::fputs((o.json ? busLoadJson(r) : formatBusLoad(r)).c_str(), stdout);
  if (o.limit > 0.0 && r.worstLoad >= o.limit) {
    std::fprintf(stderr, "adcs-bench busload: worst-case load %.3f %% reaches the limit %.3f %%\n", 100.0 * r.worstLoad,
                 100.0 * o.limit);
    return 1;
  }
  return 0;
}
}  // namespace

void addBusloadCommand(CLI::App& app, ToolRegistry& reg) {
  auto o = std::make_shared<BusloadOptions>();
  auto* sub = app.add_subcommand("busload", "per-ID rate and bus load (nominal, exact and worst-case bit stuffing) of a "
                                            "bus.log or a live bus");
  sub->footer(
      "Examples:\n"
      "  adcs-bench busload --log runs/RUN/bus.log --bitrate 1000000\n"
      "  adcs-bench busload --bus socketcan:vcan0 --bitrate 250000 --duration 30\n"
      "  adcs-bench busload --log bus.log --bitrate 250000 --limit 0.10 --json\n"
      "Worst case = Davis et al. 2007 eq. (2), the same numbers as canbusload's default; exact = the\n"
      "frame's stuff bits, as canbusload -e. Rates over the capture time (log: last - first timestamp).");
  auto* log = sub->add_option("--log", o->log, "candump -L log (bus.log of a run)");
  sub->add_option("--bus", o->bus, "bus URI: socketcan:IFACE, udp[:PORT], auto")->excludes(log);
  sub->add_option("--bitrate", o->bitrate, "bit rate [bit/s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--duration", o->duration_s, "live capture time [s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--json", o->json, "JSON instead of the table");
  sub->add_option("--limit", o->limit, "exit 1 if the worst-case load reaches this fraction")->check(CLI::Range(0.0, 10.0));
  reg.add(sub, [o]() { return runBusload(*o); });
}

}  // namespace adcs::bench::tools
