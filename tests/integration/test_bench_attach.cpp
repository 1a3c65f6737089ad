// `adcs-bench run --attach` (issue 6: "starts both processes (or attaches to running ones)"): the bench
// starts nothing, records what is on the bus of an adcs-plantd + adcs-fsw started by hand, and writes
// metrics.json from that recording and the plant's truth.csv. Checked against independent records of
// the same run: the plant's own bus.log (every frame it sent and received) and the metrics the harness
// computes from the plant's own directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "adcs/bench/child_process.hpp"
#include "adcs/bench/run_files.hpp"
#include "adcs/bench/run_harness.hpp"
#include "adcs/bench/run_metrics.hpp"
#include "adcs/daemon/run_config.hpp"

namespace {
namespace fs = std::filesystem;
namespace b = adcs::bench;
using namespace std::chrono_literals;

const std::string kBin = ADCS_BIN_DIR;
const std::string kScenario = std::string(ADCS_SCENARIO_DIR) + "/jnanam-nominal.toml";

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("adcs_attach_" + name + "_" + std::to_string(::getpid()));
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

// The frames from the first to the last SYNC, sorted. The plant's log is open for the whole window; just
// outside it the two records may differ by a frame (the ADCS's heartbeat before the plant opened its log,
// an ADCS frame after the plant closed it), and inside a cycle two senders' frames may interleave
// differently at two receivers.
std::vector<std::string> sortedSyncWindow(const fs::path& busLog) {
  auto s = b::readBusLog(busLog.string(), 0.1, true);
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error());
  if (!s) return {};
  const auto& all = s->payloads;
  std::size_t first = all.size(), last = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].rfind("080#", 0) == 0) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (first >= all.size()) return {};
  std::vector<std::string> v(all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<std::string> syncSequence(const fs::path& busLog) {
  auto s = b::readBusLog(busLog.string(), 0.1, true);
  std::vector<std::string> out;
  if (!s) return out;
  for (const auto& pl : s->payloads) {
    if (pl.rfind("080#", 0) == 0) out.push_back(pl);
  }
  return out;
}

struct HandStarted {  // adcs-plantd + adcs-fsw as an operator would start them, without the harness
  std::optional<b::ChildProcess> plant, fsw;
};
HandStarted startProcesses(const fs::path& plantDir, const std::string& bus, double duration_s) {
  HandStarted h;
  auto plant = b::ChildProcess::spawn(
      "plantd",
      {kBin + "/adcs-plantd", kScenario, "--bus", bus, "--clock", "lockstep", "--duration", std::to_string(duration_s),
       "--truth", (plantDir / "truth.csv").string(), "--bus-log", (plantDir / "bus.log").string(), "--stats",
       (plantDir / "plantd.json").string()},
      (plantDir / "plantd.log").string());
  EXPECT_TRUE(plant.has_value());
  if (plant) h.plant.emplace(std::move(*plant));
  auto fsw = b::ChildProcess::spawn("fsw", {kBin + "/adcs-fsw", "--bus", bus, "--clock", "lockstep"},
                                    (plantDir / "fsw.log").string());
  EXPECT_TRUE(fsw.has_value());
  if (fsw) h.fsw.emplace(std::move(*fsw));
  return h;
}

std::optional<b::ChildProcess> startAttach(const fs::path& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{kBin + "/adcs-bench", "run", "--attach", kScenario, "--out", (dir / "rec").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto c = b::ChildProcess::spawn("adcs-bench", argv, (dir / "bench.log").string());
  EXPECT_TRUE(c.has_value());
  if (!c) return std::nullopt;
  return std::optional<b::ChildProcess>(std::move(*c));
}
}  // namespace

TEST(BenchAttach, RecordsTheWholeRunAndMatchesThePlantsOwnRecord) {
  const fs::path dir = freshDir("whole");
  fs::create_directories(dir / "plant");
  std::string note;
  const std::string bus = b::resolveRunBus("udp", note);  // a free UDP block of its own
  auto attach = startAttach(dir, {"--bus", bus, "--plant-run", (dir / "plant").string(), "--wait", "30"});
  ASSERT_TRUE(attach);
  std::this_thread::sleep_for(300ms);  // attach first, so the recording holds the run from its start
  auto procs = startProcesses(dir / "plant", bus, 120.0);
  const auto st = attach->waitFor(90s);
  ASSERT_TRUE(st.has_value()) << "attach did not end with the plant's run\n" << slurp(dir / "bench.log");
  EXPECT_EQ(st->code, 0) << slurp(dir / "bench.log");
  ASSERT_TRUE(procs.plant->waitFor(10s).has_value());
  EXPECT_EQ(procs.plant->status()->code, 0) << slurp(dir / "plant" / "plantd.log");
  procs.fsw->stop(5000ms);

  const std::string aj = slurp(dir / "rec" / "attach.json");
  EXPECT_NE(aj.find("\"syncs\": 1200"), std::string::npos) << aj;  // 120 s at 10 Hz, every SYNC recorded
  EXPECT_NE(aj.find("\"bus_dropped\": 0"), std::string::npos) << aj;
  EXPECT_NE(aj.find("\"from_start\": true"), std::string::npos) << aj;
  EXPECT_NE(aj.find("plantd.json written"), std::string::npos) << aj;

  // The recorder heard exactly the frames the plant sent and received: same multiset from the first
  // to the last SYNC, SYNCs in the same order.
  const auto rec = sortedSyncWindow(dir / "rec" / "bus.log");
  const auto own = sortedSyncWindow(dir / "plant" / "bus.log");
  ASSERT_GT(own.size(), 1200u * 10u);
  EXPECT_EQ(rec.size(), own.size());
  EXPECT_TRUE(rec == own) << "the attached recording differs from the plant's bus.log";
  EXPECT_EQ(syncSequence(dir / "rec" / "bus.log"), syncSequence(dir / "plant" / "bus.log"));

  // metrics.json from the recording + the plant's truth equals the metrics of the plant's own files.
  auto tables = adcs::daemon::loadScenarioTables(kScenario);
  ASSERT_TRUE(tables.has_value());
  b::RunInfo info;
  info.scenario = tables->run.name;
  auto fromPlant = b::computeRunMetrics((dir / "plant").string(), *tables, info);
  auto fromRec = b::computeRunMetrics((dir / "rec").string(), *tables, info);
  ASSERT_TRUE(fromPlant.has_value()) << fromPlant.error();
  ASSERT_TRUE(fromRec.has_value()) << fromRec.error();
  EXPECT_EQ(fromRec->metrics.nominalEntry_s, fromPlant->metrics.nominalEntry_s);
  EXPECT_EQ(fromRec->metrics.sunlit.samples, fromPlant->metrics.sunlit.samples);
  EXPECT_DOUBLE_EQ(fromRec->metrics.sunlit.apeMean_deg, fromPlant->metrics.sunlit.apeMean_deg);
  EXPECT_DOUBLE_EQ(fromRec->metrics.sunlit.akeMean_deg, fromPlant->metrics.sunlit.akeMean_deg);
  EXPECT_DOUBLE_EQ(fromRec->simDuration_s, 120.0);
  const std::string mj = slurp(dir / "rec" / "metrics.json");
  EXPECT_NE(mj.find("\"clock\": \"attached\""), std::string::npos) << mj;
  EXPECT_TRUE(fs::exists(dir / "rec" / "truth.csv"));
  EXPECT_TRUE(fs::exists(dir / "rec" / "progress"));
}

TEST(BenchAttach, StopsOnSigintWithTheRecordingSoFar) {
  const fs::path dir = freshDir("sigint");
  fs::create_directories(dir / "plant");
  std::string note;
  const std::string bus = b::resolveRunBus("udp", note);
  auto attach = startAttach(dir, {"--bus", bus, "--truth", (dir / "plant" / "truth.csv").string()});
  ASSERT_TRUE(attach);
  std::this_thread::sleep_for(300ms);
  auto procs = startProcesses(dir / "plant", bus, 86400.0);  // far longer than the test
  // Let the loop run, then ^C the recorder only: the processes go on.
  for (int i = 0; i < 100 && slurp(dir / "rec" / "progress").rfind("0.0 ", 0) != std::string::npos; ++i) {
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(1s);
  attach->signal(SIGINT);
  const auto st = attach->waitFor(20s);
  ASSERT_TRUE(st.has_value()) << slurp(dir / "bench.log");
  EXPECT_TRUE(procs.plant->running()) << "attach must not stop the processes it did not start";
  procs.plant->stop(5000ms);
  procs.fsw->stop(5000ms);
  EXPECT_EQ(st->code, 0) << slurp(dir / "bench.log");
  const std::string aj = slurp(dir / "rec" / "attach.json");
  EXPECT_NE(aj.find("stopped by signal 2"), std::string::npos) << aj;
  auto s = b::readBusLog((dir / "rec" / "bus.log").string(), 0.1, false);
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->syncs, 10u);
  EXPECT_EQ(s->decodeErrors, 0u);
}

TEST(BenchAttach, NoPlantOnTheBusFailsWithOneLine) {
  const fs::path dir = freshDir("empty");
  std::string note;
  const std::string bus = b::resolveRunBus("udp", note);
  auto attach = startAttach(dir, {"--bus", bus, "--wait", "1"});
  ASSERT_TRUE(attach);
  const auto st = attach->waitFor(15s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 1);
  EXPECT_NE(slurp(dir / "bench.log").find("no SYNC on " + bus), std::string::npos) << slurp(dir / "bench.log");
  EXPECT_FALSE(fs::exists(dir / "rec" / "metrics.json"));
}
