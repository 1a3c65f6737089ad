// The closed loop between two processes over the UDP loopback fallback (issue 6, "Done when"):
//  - `adcs-bench run` runs a scenario end to end and leaves truth.csv, bus.log, metrics.json;
//  - two lock-step runs with the same seed give identical frame payload sequences;
//  - killing the flight software is detected and reported by the plant (lock-step timeout), killing
//    the plant by the flight software (SYNC lost), and a dead child fails the harness's run.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "adcs/bench/child_process.hpp"
#include "adcs/bench/run_files.hpp"
#include "adcs/bench/run_harness.hpp"

namespace {
namespace fs = std::filesystem;
namespace b = adcs::bench;
using namespace std::chrono_literals;

const std::string kBin = ADCS_BIN_DIR;
const std::string kScenarios = ADCS_SCENARIO_DIR;

// Waits (up to 20 s) until `file` contains `text`.
bool waitForText(const fs::path& file, const std::string& text) {
  for (int i = 0; i < 200; ++i) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("adcs_it_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int runBench(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{kBin + "/adcs-bench"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto c = b::ChildProcess::spawn("adcs-bench", argv, log.string());
  EXPECT_TRUE(c.has_value());
  auto st = c->waitFor(600s);
  EXPECT_TRUE(st.has_value());
  return st && st->exited ? st->code : -1;
}

// Frame payloads from the first SYNC on, without the ADCS's pre-operational announcements.
std::vector<std::string> payloads(const fs::path& busLog) {
  auto s = b::readBusLog(busLog.string(), 0.1, true);
  EXPECT_TRUE(s.has_value());
  std::vector<std::string> out;
  bool started = false;
  for (const auto& pl : s->payloads) {
    if (pl.rfind("080#", 0) == 0) started = true;
    if (!started) continue;
    if (pl.rfind("710#", 0) == 0 && pl != "710#05") continue;
    out.push_back(pl);
  }
  return out;
}
}  // namespace

TEST(IntegrationProcesses, BenchRunLeavesTheRunDirectory) {
  const fs::path dir = freshDir("run");
  const int rc = runBench({"run", kScenarios + "/jnanam-commissioning.toml", "--bus", "udp", "--clock", "lockstep",
                           "--duration", "200", "--out", (dir / "r").string()},
                          dir / "bench.log");
  ASSERT_EQ(rc, 0) << slurp(dir / "bench.log") << slurp(dir / "r" / "plantd.log");
  for (const char* f : {"scenario.toml", "truth.csv", "bus.log", "metrics.json", "plantd.log", "fsw.log"}) {
    EXPECT_TRUE(fs::exists(dir / "r" / f)) << f;
  }
  auto truth = b::readTruthCsv((dir / "r" / "truth.csv").string());
  ASSERT_TRUE(truth.has_value()) << truth.error();
  EXPECT_EQ(truth->size(), 201u);  // 1 Hz, t = 0 .. 200 s
  EXPECT_DOUBLE_EQ(truth->back().t_s, 200.0);
  auto bus = b::readBusLog((dir / "r" / "bus.log").string(), 0.1, false);
  ASSERT_TRUE(bus.has_value()) << bus.error();
  EXPECT_EQ(bus->syncs, 2000u);
  EXPECT_EQ(bus->decodeErrors, 0u);
  EXPECT_EQ(bus->perMessage["mtq_command"], 2000u) << "every SYNC answered";
  const std::string metrics = slurp(dir / "r" / "metrics.json");
  for (const char* key : {"\"scenario\"", "\"sim_duration_s\"", "\"wall_duration_s\"", "\"realtime_factor\"",
                          "\"detumble_end_s\"", "\"nominal_entry_s\"", "\"sunlit\"", "\"eclipse\"", "\"ape_mean_deg\"",
                          "\"ape_p95_deg\"", "\"ake_mean_deg\"", "\"lockstep_timeouts\": 0", "\"deadline_misses\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key << "\n" << metrics;
  }
  EXPECT_NE(slurp(dir / "bench.log").find("UDP loopback fallback"), std::string::npos) << "the fallback is announced";
}

// The online residual-dipole estimate (issue 14 item 2) reaches fsw.json (merged into metrics.json),
// the bus (0x3D0, TPDO7, 1 Hz) and metrics/telemetry.csv when a scenario enables it through
// [flight.parameters]. The bus defaults to a free UDP block; ADCS_TEST_UDP_BUS (e.g. udp:53000) pins it.
TEST(IntegrationProcesses, ResidualDipoleEstimateInFswJsonBusLogAndTelemetry) {
  const fs::path dir = freshDir("resdipole");
  std::string scenario = slurp(kScenarios + "/jnanam-nominal.toml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"parameters_file = \"../flight/jnanam.toml\"", "parameters_file = \"" + kScenarios + "/../flight/jnanam.toml\""},
           {"[flight.parameters]\n", "[flight.parameters]\n\"actuator.residualEstimation\" = 1\n"}}) {
    const auto at = scenario.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    scenario.replace(at, from.size(), to);
  }
  std::ofstream(dir / "estimating.toml") << scenario;
  const char* pinned = std::getenv("ADCS_TEST_UDP_BUS");
  const int rc = runBench({"run", (dir / "estimating.toml").string(), "--bus", pinned != nullptr ? pinned : "udp",
                           "--clock", "lockstep", "--duration", "60", "--out", (dir / "r").string(), "--quiet"},
                          dir / "bench.log");
  ASSERT_EQ(rc, 0) << slurp(dir / "bench.log") << slurp(dir / "r" / "fsw.log");

  // fsw.json: enabled and active, an estimate near the prior m_hat = (0.048, 0.051, 0.047) A m^2 after
  // 60 s (the filter starts from it with sigma 0.02), a sigma below that start and above zero.
  const std::string fsw = slurp(dir / "r" / "fsw.json");
  for (const char* key : {"\"residual_dipole\"", "\"enabled\": true", "\"active\": true", "\"dipole_B_Am2\"",
                          "\"sigma_B_Am2\"", "\"rejected\""}) {
    EXPECT_NE(fsw.find(key), std::string::npos) << key << "\n" << fsw;
  }
  const auto numbers = [&](const std::string& key) {
    std::vector<double> v;
    const auto at = fsw.find("\"" + key + "\"");
    if (at == std::string::npos) return v;
    std::size_t i = fsw.find('[', at) + 1;
    for (int k = 0; k < 3; ++k) {
      std::size_t used = 0;
      v.push_back(std::stod(fsw.substr(i), &used));
      i = fsw.find_first_of(",]", i + used) + 1;
    }
    return v;
  };
  const auto m = numbers("dipole_B_Am2");
  const auto sigma = numbers("sigma_B_Am2");
  ASSERT_EQ(m.size(), 3u);
  ASSERT_EQ(sigma.size(), 3u);
  const double mHat[3] = {0.048, 0.051, 0.047};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(m[k], mHat[k], 0.03) << "axis " << k;
    EXPECT_GT(sigma[k], 0.0) << "axis " << k;
    EXPECT_LT(sigma[k], 0.02) << "axis " << k << ": the filter learnt nothing in 60 s";
  }
  EXPECT_NE(slurp(dir / "r" / "metrics.json").find("\"residual_dipole\""), std::string::npos) << "fsw.json merged";

  // bus.log: 0x3D0 once per second with both flags set from the first estimating cycle; the last one
  // carries fsw.json's estimate of up to 1 s later: in its first minute the filter still moves ~1e-3 A m^2/s
  // away from m_hat (measured: 0.0411 -> 0.0424 on x over the last second), hence the 5e-3 tolerance.
  std::ifstream log(dir / "r" / "bus.log");
  std::string line, last;
  int frames = 0;
  while (std::getline(log, line)) {
    if (line.find(" 3D0#") == std::string::npos) continue;
    ++frames;
    last = line.substr(line.find(" 3D0#") + 5);
  }
  EXPECT_GE(frames, 59);
  EXPECT_LE(frames, 61);
  ASSERT_EQ(last.size(), 16u) << last;
  const auto byte = [&](int i) { return static_cast<unsigned>(std::stoul(last.substr(2 * static_cast<std::size_t>(i), 2), nullptr, 16)); };
  EXPECT_EQ(byte(6) & 0x03u, 0x03u) << "enabled and active: " << last;
  for (int k = 0; k < 3; ++k) {
    const auto raw = static_cast<std::int16_t>(byte(2 * k) | (byte(2 * k + 1) << 8));
    EXPECT_NEAR(raw * 2e-5, m[static_cast<std::size_t>(k)], 5e-3) << "axis " << k;
  }
  EXPECT_NEAR((byte(6) >> 2) * 1e-4, std::min(*std::max_element(sigma.begin(), sigma.end()), 0.0063), 5e-4);

  // metrics/telemetry.csv (adcs-bench metrics): the residual-dipole columns, filled in the 0x3D0 cycles.
  ASSERT_EQ(runBench({"metrics", (dir / "r").string(), "--quiet"}, dir / "metrics.log"), 0) << slurp(dir / "metrics.log");
  const std::string csv = slurp(dir / "r" / "metrics" / "telemetry.csv");
  EXPECT_NE(csv.find("res_dipole_x,res_dipole_y,res_dipole_z,res_dipole_sigma,res_estimation_enabled,res_estimate_active"),
            std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find(",1,1\n"), std::string::npos) << "a row with both flags set";
}

TEST(IntegrationProcesses, TwoLockstepRunsGiveIdenticalPayloads) {
  const fs::path dir = freshDir("det");
  for (const char* r : {"a", "b"}) {
    const int rc = runBench({"run", kScenarios + "/jnanam-commissioning.toml", "--bus", "udp", "--duration", "90",
                             "--out", (dir / r).string(), "--quiet"},
                            dir / (std::string(r) + ".log"));
    ASSERT_EQ(rc, 0) << slurp(dir / (std::string(r) + ".log"));
  }
  const auto a = payloads(dir / "a" / "bus.log");
  const auto bb = payloads(dir / "b" / "bus.log");
  ASSERT_GT(a.size(), 900u * 8u);
  ASSERT_EQ(a.size(), bb.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], bb[i]) << "first difference at frame " << i;
  EXPECT_EQ(slurp(dir / "a" / "truth.csv"), slurp(dir / "b" / "truth.csv"));
}

TEST(IntegrationProcesses, KillingTheFlightSoftwareIsReportedByThePlant) {
  const fs::path dir = freshDir("killfsw");
  std::string note;
  const std::string bus = b::resolveRunBus("udp", note);
  auto plant = b::ChildProcess::spawn("plantd",
                                      {kBin + "/adcs-plantd", kScenarios + "/jnanam-commissioning.toml", "--bus", bus,
                                       "--clock", "lockstep", "--stats", (dir / "plantd.json").string()},
                                      (dir / "plantd.log").string());
  ASSERT_TRUE(plant.has_value());
  auto fsw = b::ChildProcess::spawn("fsw", {kBin + "/adcs-fsw", "--bus", bus, "--clock", "lockstep"},
                                    (dir / "fsw.log").string());
  ASSERT_TRUE(fsw.has_value());
  // Kill the flight software once the closed loop runs (the plant has seen its telemetry).
  ASSERT_TRUE(waitForText(dir / "plantd.log", "ADCS reports mode")) << slurp(dir / "plantd.log");
  ASSERT_TRUE(plant->running()) << slurp(dir / "plantd.log");
  fsw->signal(SIGKILL);
  const auto st = plant->waitFor(20s);
  ASSERT_TRUE(st.has_value()) << "the plant did not notice";
  EXPECT_EQ(st->code, 4);
  const std::string log = slurp(dir / "plantd.log");
  EXPECT_NE(log.find("no magnetorquer command echoing SYNC"), std::string::npos) << log;
  EXPECT_NE(slurp(dir / "plantd.json").find("\"lockstep_timeouts\": 1"), std::string::npos);
}

TEST(IntegrationProcesses, KillingThePlantIsReportedByTheFlightSoftware) {
  const fs::path dir = freshDir("killplant");
  std::string note;
  const std::string bus = b::resolveRunBus("udp", note);
  auto plant = b::ChildProcess::spawn("plantd",
                                      {kBin + "/adcs-plantd", kScenarios + "/jnanam-commissioning.toml", "--bus", bus,
                                       "--clock", "lockstep"},
                                      (dir / "plantd.log").string());
  ASSERT_TRUE(plant.has_value());
  auto fsw = b::ChildProcess::spawn("fsw",
                                    {kBin + "/adcs-fsw", "--bus", bus, "--clock", "lockstep", "--lockstep-sync-loss",
                                     "1.0", "--stats", (dir / "fsw.json").string()},
                                    (dir / "fsw.log").string());
  ASSERT_TRUE(fsw.has_value());
  ASSERT_TRUE(waitForText(dir / "plantd.log", "ADCS reports mode")) << slurp(dir / "plantd.log");
  plant->signal(SIGKILL);
  std::string log;
  for (int i = 0; i < 100 && log.find("SYNC lost") == std::string::npos; ++i) {
    std::this_thread::sleep_for(100ms);
    log = slurp(dir / "fsw.log");
  }
  EXPECT_NE(log.find("SYNC lost"), std::string::npos) << log;
  // Both watchdog stages (in lock-step relaxed to the same wall time): coils off, then EMCY and Stand-by.
  EXPECT_NE(log.find("magnetorquers commanded off"), std::string::npos) << log;
  EXPECT_NE(log.find("EMCY, Stand-by requested"), std::string::npos) << log;
  EXPECT_TRUE(fsw->running()) << "the flight software keeps running without the plant";
  const auto st = fsw->stop(5000ms);
  EXPECT_TRUE(st.exited) << st.describe();
  EXPECT_NE(slurp(dir / "fsw.json").find("\"sync_losses\": 1"), std::string::npos);
  EXPECT_NE(slurp(dir / "fsw.json").find("\"sync_silences\": 1"), std::string::npos);
}

TEST(IntegrationProcesses, ADeadChildFailsTheHarnessRunWithItsStatus) {
  const fs::path dir = freshDir("dead");
  // A fake flight software that exits with status 7 after printing a line.
  const fs::path fake = dir / "fake-fsw";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho 'fake flight software giving up'\nsleep 0.5\nexit 7\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  const int rc = runBench({"run", kScenarios + "/jnanam-commissioning.toml", "--bus", "udp", "--duration", "50",
                           "--out", (dir / "r").string(), "--fsw", fake.string()},
                          dir / "bench.log");
  EXPECT_EQ(rc, 1);
  const std::string log = slurp(dir / "bench.log");
  EXPECT_NE(log.find("adcs-fsw died during the run (exit status 7)"), std::string::npos) << log;
  EXPECT_NE(log.find("fake flight software giving up"), std::string::npos) << log;
  EXPECT_NE(slurp(dir / "r" / "metrics.json").find("\"completed\": false"), std::string::npos);
}

TEST(IntegrationProcesses, BadCommandLinesAndScenariosEndWithOneClearLine) {
  const fs::path dir = freshDir("bad");
  {
    std::ofstream f(dir / "typo.toml");
    f << "[run]\nduration_s = 10\n[fligth]\norbit_frame = \"jnanam\"\n";
  }
  struct Case {
    std::vector<std::string> argv;
    std::string expect;
  } cases[] = {
      {{kBin + "/adcs-bench", "run", (dir / "typo.toml").string()}, "fligth: unknown top-level table"},
      {{kBin + "/adcs-bench", "run", (dir / "missing.toml").string()}, "no such scenario file"},
      {{kBin + "/adcs-bench", "run", kScenarios + "/jnanam-nominal.toml", "--clock", "warp"}, "bad clock 'warp'"},
      {{kBin + "/adcs-bench", "frobnicate"}, "adcs-bench:"},
      {{kBin + "/adcs-plantd", (dir / "typo.toml").string()}, "fligth: unknown top-level table"},
      {{kBin + "/adcs-plantd", kScenarios + "/jnanam-nominal.toml", "--clock", "scaled:0"}, "bad clock"},
      {{kBin + "/adcs-plantd", kScenarios + "/jnanam-nominal.toml", "--bus", "carrier-pigeon:1"}, "adcs-plantd:"},
      {{kBin + "/adcs-fsw", "--param", "control.kp.q=1"}, "unknown flight parameter 'control.kp.q'"},
      {{kBin + "/adcs-fsw", "--clock", "fast"}, "bad clock 'fast'"},
      // adcs-fsw's run configuration: the scenario's tables and the overrides, with adcs_run_config's bounds.
      {{kBin + "/adcs-fsw", "--scenario", (dir / "typo.toml").string()}, "fligth: unknown top-level table"},
      {{kBin + "/adcs-fsw", "--scenario", (dir / "missing.toml").string()}, "no such scenario file"},
      {{kBin + "/adcs-fsw", "--sensor-deadline", "0.5"}, "bus.sensor_deadline_s: must be in (0, 0.1]"},
      {{kBin + "/adcs-fsw", "--scenario", kScenarios + "/jnanam-nominal.toml", "--sync-standby-periods", "2"},
       "bus.sync_standby_periods: must not be below bus.sync_loss_periods"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const fs::path log = dir / ("case" + std::to_string(i++) + ".log");
    auto p = b::ChildProcess::spawn("case", c.argv, log.string());
    ASSERT_TRUE(p.has_value());
    const auto st = p->waitFor(20s);
    ASSERT_TRUE(st.has_value()) << c.argv[1];
    EXPECT_TRUE(st->exited && st->code != 0) << c.argv[1] << " " << st->describe();
    const std::string text = slurp(log);
    EXPECT_NE(text.find(c.expect), std::string::npos) << text;
    EXPECT_LE(std::count(text.begin(), text.end(), '\n'), 1) << "one line: " << text;
  }
  for (const char* exe : {"/adcs-bench", "/adcs-plantd", "/adcs-fsw"}) {
    auto p = b::ChildProcess::spawn("help", {kBin + exe, "--help"}, (dir / "help.log").string());
    ASSERT_TRUE(p.has_value());
    const auto st = p->waitFor(10s);
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(st->code, 0) << exe;
    EXPECT_NE(slurp(dir / "help.log").find("Usage"), std::string::npos) << exe;
  }
}
