// adcs-obc: the OBC's command tool for the ADCS, like `cansend` for this ICD (issue 6).
//   adcs-obc [--bus URI] [--timeout S] mode standby|detumbling|nominal|safe
//   adcs-obc profile nadir | profile off-nadir ROLL_DEG PITCH_DEG
//   adcs-obc upload-tle FILE            (two lines; validated by the ADCS before it replaces the active TLE)
//   adcs-obc get NAME|INDEX:SUB         (object-dictionary entry, docs/icd.md)
//   adcs-obc set NAME|INDEX:SUB VALUE   (physical value, scaled by the entry)
//   adcs-obc nmt start|stop|preop|reset|reset-comm
//   adcs-obc status                     (mode, cycle count, fault counters, heartbeat state, residual dipole)
// Exit status: 0 done, 1 SDO abort / no answer, 2 bad command line, 3 bus error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "adcs/bench/obc_client.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo_client.hpp"
#include "adcs/protocol/transport/open_bus.hpp"

namespace {
namespace p = adcs::protocol;
namespace t = adcs::protocol::transport;

using Failure = adcs::bench::ObcFailure;
using Obc = adcs::bench::ObcClient;
using adcs::bench::numericBytes;

const p::OdEntry* findEntry(const std::string& key) {
  const auto od = p::adcsObjectDictionary();
  for (const auto& e : od) {
    if (e.name == key) return &e;
  }
  unsigned index = 0, sub = 0;
  if (std::sscanf(key.c_str(), "%x:%u", &index, &sub) == 2 || std::sscanf(key.c_str(), "0x%x:%u", &index, &sub) == 2) {
    return p::findOdEntry(od, p::SdoAddress{static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub)});
  }
  return nullptr;
}

std::string formatValue(const p::OdEntry& e, const std::vector<std::uint8_t>& bytes) {
  if (e.type == p::OdType::VisibleString) return std::string(bytes.begin(), bytes.end());
  auto raw = p::odRawFromBytes(e, bytes);
  if (!raw) return fmt::format("(bad value: {})", p::describe(raw.error()));
  return fmt::format("{:.10g} {}", p::odPhysicalFromRaw(e, *raw), e.unit);
}

const char* modeText(p::AdcsMode m) {
  switch (m) {
    case p::AdcsMode::Standby: return "stand-by";
    case p::AdcsMode::Detumbling: return "detumbling";
    case p::AdcsMode::Nominal: return "nominal";
    case p::AdcsMode::Safe: return "safe";
  }
  return "?";
}

int fail(const Failure& f) {
  std::fprintf(stderr, "adcs-obc: %s\n", f.text.c_str());
  return f.code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs-obc: send OBC commands to the ADCS over the bus (SDO to node 0x10, NMT)"};
  app.require_subcommand(1);
  std::string busUri = "auto";
  double timeout_s = 1.0;
  app.add_option("--bus", busUri, "bus URI: socketcan:IFACE, udp:PORT or auto")->capture_default_str();
  app.add_option("--timeout", timeout_s, "SDO answer timeout [s]")->capture_default_str();
  std::string arg1, arg2;
  double num1 = 0, num2 = 0;
  auto* mode = app.add_subcommand("mode", "request an ADCS mode (OD 0x2000)");
  mode->add_option("mode", arg1, "standby, detumbling, nominal or safe")->required()
      ->check(CLI::IsMember({"standby", "detumbling", "nominal", "safe"}));
  auto* profile = app.add_subcommand("profile", "set the attitude profile (OD 0x2010): nadir, or off-nadir ROLL PITCH [deg]");
  profile->add_option("profile", arg1, "nadir or off-nadir")->required()->check(CLI::IsMember({"nadir", "off-nadir"}));
  profile->add_option("roll_deg", num1, "off-nadir roll about the orbit Z axis [deg]");
  profile->add_option("pitch_deg", num2, "off-nadir pitch about the orbit Y axis [deg]");
  auto* tle = app.add_subcommand("upload-tle", "upload a TLE (OD 0x3100:1, segmented; validated by the ADCS)");
  tle->add_option("file", arg1, "file with the two TLE lines (a name line before them is allowed)")->required()
      ->check(CLI::ExistingFile);
  auto* get = app.add_subcommand("get", "read an object-dictionary entry");
  get->add_option("entry", arg1, "entry name (e.g. kpGain_X) or INDEX:SUB in hex:dec (e.g. 2100:1)")->required();
  auto* set = app.add_subcommand("set", "write an object-dictionary entry");
  set->add_option("entry", arg1, "entry name or INDEX:SUB")->required();
  set->add_option("value", num1, "physical value")->required();
  auto* nmt = app.add_subcommand("nmt", "NMT command to the ADCS");
  nmt->add_option("command", arg1, "start, stop, preop, reset or reset-comm")->required()
      ->check(CLI::IsMember({"start", "stop", "preop", "reset", "reset-comm"}));
  auto* status = app.add_subcommand("status", "mode, cycles, fault counters and heartbeat of the ADCS");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "adcs-obc: %s (see --help)\n", e.what());
    return 2;
  }
  if (!(timeout_s > 0.0)) return fail({2, "--timeout must be > 0"});
  t::BusOptions bo;
  bo.log = [](t::LogLevel level, std::string_view line) {
    if (level != t::LogLevel::Info) std::fprintf(stderr, "adcs-obc: %.*s\n", static_cast<int>(line.size()), line.data());
  };
  auto bus = t::openBus(busUri, bo);
  if (!bus) return fail({3, bus.error().message});
  Obc obc(std::move(*bus), timeout_s);
  // Give the UDP fallback's peer discovery a moment (no effect on SocketCAN).
  std::this_thread::sleep_for(std::chrono::milliseconds(30));

  const auto doSet = [&](const p::OdEntry& e, const std::vector<std::uint8_t>& b) -> int {
    auto r = obc.transfer({e.index, e.subindex}, &b);
    if (!r) return fail(r.error());
    return 0;
  };
  if (mode->parsed()) {
    if (auto r = obc.requestMode(arg1); !r) return fail(r.error());
    std::printf("mode request %s accepted\n", arg1.c_str());
    return 0;
  }
  if (profile->parsed()) {
    const auto od = p::adcsObjectDictionary();
    const auto put = [&](std::uint8_t sub, double v) -> int {
      const p::OdEntry* e = p::findOdEntry(od, {p::od::kAttitudeProfile, sub});
      auto b = numericBytes(*e, v);
      if (!b) return fail(b.error());
      return doSet(*e, *b);
    };
    // q_RO of an off-nadir attitude: roll about orbit Z, then pitch about orbit Y (small rotations).
    const double r = (arg1 == "nadir" ? 0.0 : num1) * M_PI / 180.0;
    const double y = (arg1 == "nadir" ? 0.0 : num2) * M_PI / 180.0;
    const double ang = std::sqrt(r * r + y * y);
    const double s = ang > 0 ? std::sin(ang / 2) / ang : 0.0;
    int rc = put(1, 2);
    if (rc == 0) rc = put(2, std::cos(ang / 2));
    if (rc == 0) rc = put(3, 0.0);
    if (rc == 0) rc = put(4, y * s);
    if (rc == 0) rc = put(5, r * s);
    if (rc == 0) rc = put(6, 1);
    if (rc == 0) std::printf("profile %s applied\n", arg1.c_str());
    return rc;
  }
  if (tle->parsed()) {
    std::ifstream in(arg1);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) {
      while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
      if (l.size() >= 2 && (l.rfind("1 ", 0) == 0 || l.rfind("2 ", 0) == 0)) lines.push_back(l);
    }
    if (lines.size() != 2) return fail({2, fmt::format("{}: expected one TLE (a line 1 and a line 2)", arg1)});
    const std::string text = lines[0] + "\n" + lines[1] + "\n";
    const std::vector<std::uint8_t> b(text.begin(), text.end());
    auto r = obc.transfer(p::od::kTleUpload, &b);
    if (!r) return fail(r.error());
    std::printf("TLE accepted by the ADCS\n");
    return 0;
  }
  if (get->parsed() || set->parsed()) {
    const p::OdEntry* e = findEntry(arg1);
    if (e == nullptr) return fail({2, fmt::format("no object-dictionary entry '{}' (docs/icd.md)", arg1)});
    if (set->parsed()) {
      if (e->type == p::OdType::VisibleString) return fail({2, fmt::format("{} is a string entry", e->name)});
      auto b = numericBytes(*e, num1);
      if (!b) return fail(b.error());
      if (int rc = doSet(*e, *b); rc != 0) return rc;
      std::printf("%s = %.10g %s\n", std::string(e->name).c_str(), num1, std::string(e->unit).c_str());
      return 0;
    }
    auto r = obc.transfer({e->index, e->subindex}, nullptr);
    if (!r) return fail(r.error());
    std::printf("%s = %s\n", std::string(e->name).c_str(), formatValue(*e, *r).c_str());
    return 0;
  }
  if (nmt->parsed()) {
    if (auto r = obc.nmt(arg1); !r) return fail(r.error());
    std::printf("NMT %s sent to node 0x10\n", arg1.c_str());
    return 0;
  }
  if (status->parsed()) {
    std::optional<p::Heartbeat> hb;
    std::optional<p::AdcsRateEstimate> rate;
    std::optional<p::AdcsResidualDipole> residual;  // 1 Hz: the 1.2 s window holds one
    obc.listen(1.2, hb, rate, &residual);
    if (!hb && !rate) return fail({1, fmt::format("no ADCS heartbeat or telemetry on the bus within 1.2 s")});
    if (hb) std::printf("heartbeat: NMT state 0x%02X\n", static_cast<unsigned>(hb->state));
    if (rate) std::printf("telemetry: mode %s, eclipse %s, estimate %s, SYNC %u\n", modeText(rate->mode),
                          rate->eclipse ? "yes" : "no", rate->estimateValid ? "valid" : "not valid", rate->syncCounter);
    if (residual) {
      const auto& m = residual->dipole_B_Am2;
      const std::string sigma = residual->sigma_Am2 >= p::kResidualDipoleSigmaMax_Am2 - 1e-12
                                    ? std::string(">= 0.0063 A m^2 (or no estimate)")
                                    : fmt::format("{:.4f} A m^2", residual->sigma_Am2);
      std::printf("residual dipole (0x3D0): %.5f %.5f %.5f A m^2 (%s, estimation %s), 1-sigma max %s\n", m[0], m[1],
                  m[2], residual->estimateActive ? "online estimate" : "m_hat", residual->estimationEnabled ? "on" : "off",
                  sigma.c_str());
    }
    for (const char* name : {"currentMode", "cycleCount", "lastSyncCounter", "missedDeadlines", "staleSensorFrames",
                             "syncErrors", "invalidMeasurements", "estimatorResets", "canErrors", "sdoAborts"}) {
      const p::OdEntry* e = findEntry(name);
      if (e == nullptr) continue;
      auto r = obc.transfer({e->index, e->subindex}, nullptr);
      if (!r) return fail(r.error());
      std::printf("%-20s %s\n", name, formatValue(*e, *r).c_str());
    }
    return 0;
  }
  return 2;
}
