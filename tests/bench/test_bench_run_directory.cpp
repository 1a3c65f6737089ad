// A run directory written by `adcs-bench run` is self-contained and re-analysable anywhere: a short
// lock-step run of a scenario whose parameter file is named by a path relative to the scenario, then the
// scenario's folder deleted, the run directory moved, and `adcs-bench metrics` and `adcs-bench report`
// run on it from another working directory. Also a run directory of the old kind (the scenario copied
// verbatim, its parameter file unresolvable): `metrics` warns and still evaluates it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/child_process.hpp"
#include "shell_helpers.hpp"

namespace {
namespace fs = std::filesystem;
namespace b = adcs::bench;
using adcs::bench::test::sh;
using adcs::bench::test::slurp;
using namespace std::chrono_literals;

const fs::path kSource = ADCS_SOURCE_DIR;
const std::string kBench = std::string(ADCS_BIN_DIR) + "/adcs-bench";

std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
// One number of metrics.json by its path, read by python's json (an independent parser).
double jsonNumber(const fs::path& file, const std::string& path) {
  int rc = 0;
  const std::string out = sh(fmt::format("/usr/bin/python3 -c \"import json,sys,functools; "
                                         "print(functools.reduce(lambda d,k: d[k], sys.argv[2].split('.'), json.load(open(sys.argv[1]))))\" "
                                         "'{}' '{}'", file.string(), path), rc);
  EXPECT_EQ(rc, 0) << path << ": " << out;
  return rc == 0 ? std::stod(out) : -1.0;
}
}  // namespace

TEST(BenchRunDirectory, ShortRunIsReanalysedFromAnotherPlaceAndDirectory) {
  const fs::path t = fs::temp_directory_path() / fmt::format("adcs_bench_rundir_{}", ::getpid());
  fs::remove_all(t);
  fs::create_directories(t / "scen" / "params");
  fs::create_directories(t / "cwd");
  // jnanam-nominal, 300 s, evaluated from t = 0, its parameter file in a folder next to the scenario.
  fs::copy_file(kSource / "config/flight/jnanam.toml", t / "scen" / "params" / "jnanam.toml");
  std::string scenario = slurp(kSource / "config/scenarios/jnanam-nominal.toml");
  scenario = replaceOnce(scenario, "duration_s = 11336.0", "duration_s = 300.0");
  scenario = replaceOnce(scenario, "metrics_start_s = 5668.0", "metrics_start_s = 0.0");
  scenario = replaceOnce(scenario, "parameters_file = \"../flight/jnanam.toml\"", "parameters_file = \"params/jnanam.toml\"");
  std::ofstream(t / "scen" / "short.toml") << scenario;

  // adcs-fsw behind a wrapper that records its command line.
  const fs::path wrapper = t / "fsw-wrapper.sh";
  std::ofstream(wrapper) << fmt::format("#!/bin/sh\necho \"$@\" > '{}'\nexec '{}/adcs-fsw' \"$@\"\n",
                                        (t / "fsw-args").string(), ADCS_BIN_DIR);
  fs::permissions(wrapper, fs::perms::owner_all);

  auto run = b::ChildProcess::spawn("adcs-bench",
                                    {kBench, "run", (t / "scen" / "short.toml").string(), "--bus", "udp", "--clock",
                                     "lockstep", "--out", (t / "runs" / "r").string(), "--fsw", wrapper.string(), "--quiet"},
                                    (t / "run.log").string());
  ASSERT_TRUE(run.has_value()) << run.error();
  const auto st = run->waitFor(120s);
  ASSERT_TRUE(st.has_value() && st->success()) << slurp(t / "run.log") << slurp(t / "runs" / "r" / "fsw.log");
  EXPECT_EQ(slurp(t / "runs" / "r" / "flight-parameters.toml"), slurp(t / "scen" / "params" / "jnanam.toml"));
  EXPECT_NE(slurp(t / "fsw-args").find("--params " + (t / "runs" / "r" / "flight-parameters.toml").string()),
            std::string::npos)
      << "adcs-fsw is given the run directory's copy: " << slurp(t / "fsw-args");

  // Nothing of the scenario's folder is left, and the run directory lives somewhere else now.
  fs::remove_all(t / "scen");
  fs::create_directories(t / "moved");
  fs::rename(t / "runs" / "r", t / "moved" / "r");

  int rc = 0;
  std::string out = sh(fmt::format("cd '{}' && '{}' metrics ../moved/r --quiet", (t / "cwd").string(), kBench), rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
  const fs::path metrics = t / "moved" / "r" / "metrics.json";
  // 301 truth samples (1 Hz, 0..300 s) in the window, split sunlit/eclipse by the harness; the error
  // metric's APE over the same window, and its sunlit x axis equal to the harness's (docs/bench.md).
  const double harnessSamples = jsonNumber(metrics, "pointing.sunlit.samples") + jsonNumber(metrics, "pointing.eclipse.samples");
  EXPECT_EQ(harnessSamples, 301.0);
  EXPECT_EQ(jsonNumber(metrics, "error_metric.ape.all.angle.n"), 301.0);
  EXPECT_GT(jsonNumber(metrics, "error_metric.ake.all.angle.n"), 0.0) << "valid estimates on the bus";
  const double sunlit = jsonNumber(metrics, "pointing.sunlit.samples");
  if (sunlit > 0) {
    EXPECT_NEAR(jsonNumber(metrics, "error_metric.ape.sunlit.x.mean_abs_deg"),
                jsonNumber(metrics, "pointing.sunlit.ape_axis_mean_deg.x"), 1e-6);
  }

  out = sh(fmt::format("cd '{}' && '{}' report ../moved/r", (t / "cwd").string(), kBench), rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::is_regular_file(t / "moved" / "r" / "index.html")) << out;
  EXPECT_GT(fs::file_size(t / "moved" / "r" / "figures" / "ape.png"), 1000u) << out;
  EXPECT_NE(slurp(t / "moved" / "r" / "index.html").find("href='flight-parameters.toml'"), std::string::npos);
  // The estimator's aid sources (fsw.json, docs/flight.md "Aid-source status"): the magnetometer is fused
  // every estimating cycle, its rejections are the mag_gated counter, and the report shows the table.
  EXPECT_GT(jsonNumber(metrics, "fsw.aid_sources.magnetometer.tested"), 0.0);
  EXPECT_EQ(jsonNumber(metrics, "fsw.aid_sources.magnetometer.rejected"), jsonNumber(metrics, "fsw.mag_gated"));
  EXPECT_EQ(jsonNumber(metrics, "fsw.aid_sources.sun.rejected"), jsonNumber(metrics, "fsw.sun_gated"));
  EXPECT_NE(slurp(t / "moved" / "r" / "index.html").find("Estimator aid sources"), std::string::npos);

  // The old kind of run directory: the scenario as the user wrote it, "params/jnanam.toml" now unresolvable.
  std::ofstream(t / "moved" / "r" / "scenario.toml") << scenario;
  out = sh(fmt::format("cd '{}' && '{}' metrics ../moved/r --quiet", (t / "cwd").string(), kBench), rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("warning"), std::string::npos) << out;
  EXPECT_NE(out.find("flight.parameters_file: no such file"), std::string::npos) << out;
  EXPECT_EQ(jsonNumber(metrics, "error_metric.ape.all.angle.n"), 301.0);
  fs::remove_all(t);
}
