// The tools that work on a recorded bus.log, on a genuine one: a short lock-step `adcs-bench run` of
// jnanam-nominal (300 s, UDP), recorded once for the suite, then
//  - `adcs-bench conformance --log RUN/bus.log --target fsw|plant` (passive mode): every rule a log can
//    show passes, the stimulus rules and (lock-step, from metrics.json) the timing rules are SKIP;
//    a truncated copy gives a clear error (exit 2);
//  - `adcs-bench replay RUN/bus.log` against a fresh REAL adcs-fsw started with the command line the
//    harness gave the recorded one (its parameters: RUN/flight-parameters.toml and the scenario's
//    [flight.parameters] overrides), on another UDP port, answer pacing: 0 mismatching cycles with the
//    documented ignore list (the ADCS heartbeat 0x710 only).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/child_process.hpp"
#include "shell_helpers.hpp"
#include "adcs/bench/host.hpp"

namespace {
namespace fs = std::filesystem;
namespace b = adcs::bench;
using adcs::bench::test::sh;
using adcs::bench::test::slurp;
using namespace std::chrono_literals;

const fs::path kSource = ADCS_SOURCE_DIR;
// ADCS_TEST_BIN_DIR: the programs of another build (e.g. a copy made while flight/ is being edited).
const std::string kBin = std::getenv("ADCS_TEST_BIN_DIR") != nullptr ? std::getenv("ADCS_TEST_BIN_DIR") : ADCS_BIN_DIR;
const std::string kBench = kBin + "/adcs-bench";

// The verdict column of `rule` in a conformance table ("" when the rule is not listed).
std::string verdictOf(const std::string& table, const std::string& rule) {
  std::istringstream in(table);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string id, verdict;
    if (l >> id >> verdict && id == rule) return verdict;
  }
  return "";
}

class RecordedRun : public ::testing::Test {
 protected:
  static inline fs::path dir;
  static inline fs::path run;
  static inline std::string failure;

  static void SetUpTestSuite() {
    dir = fs::temp_directory_path() / fmt::format("adcs_bench_recorded_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    run = dir / "r";
    std::string scenario = slurp(kSource / "config/scenarios/jnanam-nominal.toml");
    const std::string from = "duration_s = 11336.0", rel = "parameters_file = \"../flight/jnanam.toml\"";
    if (scenario.find(from) == std::string::npos || scenario.find(rel) == std::string::npos) {
      failure = "config/scenarios/jnanam-nominal.toml changed: no 'duration_s = 11336.0' or parameters_file";
      return;
    }
    scenario.replace(scenario.find(from), from.size(), "duration_s = 300.0");
    scenario.replace(scenario.find(rel), rel.size(), "parameters_file = \"" + (kSource / "config/flight/jnanam.toml").string() + "\"");
    std::ofstream(dir / "short.toml") << scenario;
    // adcs-fsw behind a wrapper that records its command line, one argument a line.
    const fs::path wrapper = dir / "fsw-wrapper.sh";
    std::ofstream(wrapper) << fmt::format("#!/bin/sh\nprintf '%s\\n' \"$@\" > '{}'\nexec '{}/adcs-fsw' \"$@\"\n",
                                          (dir / "fsw-args").string(), kBin);
    fs::permissions(wrapper, fs::perms::owner_all);
    auto child = b::ChildProcess::spawn("adcs-bench",
                                        {kBench, "run", (dir / "short.toml").string(), "--bus", "udp", "--clock", "lockstep",
                                         "--out", run.string(), "--fsw", wrapper.string(), "--quiet"},
                                        (dir / "run.log").string());
    if (!child) {
      failure = child.error();
      return;
    }
    const auto st = child->waitFor(120s);
    if (!st || !st->success()) failure = "adcs-bench run failed: " + slurp(dir / "run.log") + slurp(run / "fsw.log");
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
  }
  void SetUp() override {
    if (!failure.empty()) GTEST_FAIL() << failure;
  }
};

TEST_F(RecordedRun, PassiveConformanceOfTheRecordedLog) {
  for (const std::string target : {"fsw", "plant"}) {
    SCOPED_TRACE(target);
    int rc = 0;
    const fs::path junit = dir / (target + ".xml");
    const std::string out =
        sh(fmt::format("'{}' conformance --target {} --log '{}' --junit '{}'", kBench, target, (run / "bus.log").string(), junit.string()), rc);
    EXPECT_EQ(rc, 0) << out;
    // The clock is taken from metrics.json beside the log.
    EXPECT_NE(out.find("clock lockstep (\"clock\": \"lockstep\" in"), std::string::npos) << out;
    EXPECT_NE(out.find(" 0 with an unknown COB-ID, 0 malformed"), std::string::npos) << out;
    EXPECT_EQ(out.find(" FAIL "), std::string::npos) << out;
    // What a log can show is judged and passes; the rest is SKIP with its reason.
    const std::vector<std::string> judged = target == "fsw"
        ? std::vector<std::string>{"ICD-001", "ICD-002", "ICD-004", "ICD-010", "ICD-011"}
        : std::vector<std::string>{"ICD-001", "ICD-002", "ICD-004", "ICD-040", "ICD-042", "ICD-043", "ICD-044", "ICD-045"};
    for (const auto& r : judged) EXPECT_EQ(verdictOf(out, r), "PASS") << r << "\n" << out;
    const std::vector<std::string> timing = target == "fsw" ? std::vector<std::string>{"ICD-003", "ICD-012", "ICD-013"}
                                                            : std::vector<std::string>{"ICD-003", "ICD-041"};
    for (const auto& r : timing) EXPECT_EQ(verdictOf(out, r), "SKIP") << r << "\n" << out;
    EXPECT_EQ(verdictOf(out, target == "fsw" ? "ICD-015" : "ICD-046"), "SKIP") << out;
    EXPECT_NE(out.find("needs a live target"), std::string::npos) << out;
    EXPECT_NE(out.find("a lock-step log's timestamps are bus time"), std::string::npos) << out;
    // JUnit: one testcase per rule, no failure, the SKIPs as skipped (python's XML parser checks it).
    const std::string py = fmt::format(
        "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as ET; s = ET.parse(sys.argv[1]).getroot().find('testsuite'); "
        "c = s.findall('testcase'); print(len(c), s.get('failures'), s.get('skipped'), sum(1 for x in c if x.find('skipped') is not None))\" '{}'",
        junit.string());
    const std::string counts = sh(py, rc);
    ASSERT_EQ(rc, 0) << counts;
    int n = 0, failures = -1, skipped = -1, skippedCases = -2;
    std::istringstream(counts) >> n >> failures >> skipped >> skippedCases;
    EXPECT_GE(n, target == "fsw" ? 30 : 15) << counts;
    EXPECT_EQ(failures, 0) << counts;
    EXPECT_EQ(skipped, skippedCases) << counts;
    EXPECT_GT(skipped, 0) << counts;
  }
  // A truncated copy (a recorder killed in the middle of a line): a clear error naming the line, exit 2.
  const std::string log = slurp(run / "bus.log");
  std::ofstream(dir / "cut.log") << log.substr(0, log.size() / 2 + 7);
  int rc = 0;
  std::string out = sh(fmt::format("'{}' conformance --target fsw --log '{}'", kBench, (dir / "cut.log").string()), rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("truncated log?"), std::string::npos) << out;
  out = sh(fmt::format("'{}' conformance --target fsw --log '{}'", kBench, (dir / "missing.log").string()), rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("cannot read"), std::string::npos) << out;
}

TEST_F(RecordedRun, ReplayToAFreshRealFlightSoftwareMatchesTheRecording) {
  // The recorded adcs-fsw's command line, with its own bus and stats file.
  std::vector<std::string> args;
  {
    std::istringstream in(slurp(dir / "fsw-args"));
    std::string a;
    while (std::getline(in, a)) args.push_back(a);
  }
  ASSERT_FALSE(args.empty()) << "no recorded adcs-fsw command line";
  int port = 30000 + (::getpid() % 900) * 16;
  while (!b::udpBlockFree(static_cast<std::uint16_t>(port)) && port < 45000) port += 16;
  const std::string bus = fmt::format("udp:{}", port);
  std::vector<std::string> argv{kBin + "/adcs-fsw"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    argv.push_back(args[i]);
    if ((args[i] == "--bus" || args[i] == "--stats") && i + 1 < args.size()) {
      argv.push_back(args[i] == "--bus" ? bus : (dir / "replay-fsw.json").string());
      ++i;
    }
  }
  // The harness gives adcs-fsw RUN_DIR/scenario.toml, whose [flight] names the copied parameter file
  // (docs/running.md "adcs-fsw --scenario"; h-config).
  EXPECT_NE(slurp(dir / "fsw-args").find("--scenario\n" + run.string() + "/scenario.toml\n"), std::string::npos) << slurp(dir / "fsw-args");
  EXPECT_NE(slurp(run / "scenario.toml").find("parameters_file = \"flight-parameters.toml\""), std::string::npos);
  EXPECT_TRUE(fs::exists(run / "flight-parameters.toml"));
  EXPECT_NE(slurp(dir / "fsw-args").find("lockstep"), std::string::npos);
  auto fsw = b::ChildProcess::spawn("adcs-fsw", argv, (dir / "replay-fsw.log").string());
  ASSERT_TRUE(fsw.has_value()) << fsw.error();
  std::this_thread::sleep_for(300ms);
  int rc = 0;
  const std::string out = sh(fmt::format("'{}' replay '{}' --bus {} --pacing answer", kBench, (run / "bus.log").string(), bus), rc);
  fsw->stop(2000ms);
  EXPECT_EQ(rc, 0) << out << slurp(dir / "replay-fsw.log");
  // 300 s = ~3000 cycles, every one identical, and the SDO/EMCY sequence too.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("replay: ([0-9]+) cycles, ([0-9]+) matching, 0 with a mismatch"))) << out;
  EXPECT_GE(std::stoi(m[1].str()), 2990) << out;
  EXPECT_EQ(m[1].str(), m[2].str()) << out;
  EXPECT_NE(out.find("0 answer timeouts"), std::string::npos) << out;
  EXPECT_NE(out.find("replay: PASS"), std::string::npos) << out;
}

}  // namespace
