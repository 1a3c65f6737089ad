// `adcs-bench replay bus.log --bus URI`: the plant's side of a recording played to a flight software, its
// answers compared with the recorded ones.
#include <cstdio>
#include <sstream>

#include "adcs/bench/tools/replay.hpp"
#include "adcs/bench/tools/tool_registry.hpp"
#include "adcs/protocol/transport/open_bus.hpp"

namespace adcs::bench::tools {

void addReplayCommand(CLI::App& app, ToolRegistry& reg) {
  struct Opts {
    std::string log;
    std::string bus;
    std::string pacing = "answer";
    int timeout_ms = 500;
    std::vector<std::string> ignore{"710"};
    std::size_t cycles = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("replay", "play the plant's side of a bus.log to a flight software and compare its answers");
  sub->footer(
      "Examples:\n"
      "  adcs-fsw --bus socketcan:vcan0 ... &\n"
      "  adcs-bench replay runs/RUN/bus.log --bus socketcan:vcan0\n"
      "  adcs-bench replay bus.log --bus udp:47400 --pacing log --cycles 600\n"
      "  adcs-bench replay bus.log --bus socketcan:vcan0 --ignore 710 --ignore 1D0\n"
      "Exit 0 when every cycle's answers are identical to the recording, 1 otherwise, 2 on bad input.\n"
      "Meaningful for lock-step recordings (deterministic answers); real-time logs differ in timing.");
  sub->add_option("log", o->log, "recorded bus.log (candump -L)")->required();
  sub->add_option("--bus", o->bus, "bus URI of the flight software (socketcan:IFACE, udp[:PORT], auto)")->required();
  sub->add_option("--pacing", o->pacing, "answer: as fast as it answers; log: recorded (canplayer) timing")
      ->capture_default_str()
      ->check(CLI::IsMember({"answer", "log"}));
  sub->add_option("--timeout", o->timeout_ms, "answer pacing: wait per cycle [ms]")->capture_default_str();
  sub->add_option("--ignore", o->ignore, "COB-ID (hex) not compared (repeatable; default 710)");
  sub->add_option("--cycles", o->cycles, "replay only the first N cycles");
  reg.add(sub, [o]() -> int {
    ReplayOptions ro;
    ro.pacing = o->pacing == "log" ? ReplayPacing::Log : ReplayPacing::Answer;
    ro.timeout = std::chrono::milliseconds(o->timeout_ms);
    ro.maxCycles = o->cycles;
    ro.ignore.clear();
    for (const auto& s : o->ignore) {
      try {
        ro.ignore.insert(static_cast<std::uint32_t>(std::stoul(s, nullptr, 16)));
      } catch (const std::exception&) {
        std::fprintf(stderr, "adcs-bench replay: --ignore %s is not a hex COB-ID\n", s.c_str());
        return 2;
      }
    }
    auto script = loadReplayScript(o->log, ro.ignore);
    if (!script) {
      std::fprintf(stderr, "adcs-bench replay: %s\n", script.error().c_str());
      return 2;
    }
    auto bus = protocol::transport::openBus(o->bus);
    if (!bus) {
      std::fprintf(stderr, "adcs-bench replay: %s\n", bus.error().message.c_str());
      return 2;
    }
    const auto r = runReplay(*script, **bus, ro);
    std::fputs(formatReplay(r).c_str(), stdout);
    return r.ok() ? 0 : 1;
  });
}

}  // namespace adcs::bench::tools
