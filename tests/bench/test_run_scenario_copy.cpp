// The run directory's scenario.toml (bench/include/adcs/bench/run_harness.hpp, docs/running.md "The run
// directory"): the files its path-valued keys name are copied next to it, only those values change, the
// directory can be moved and still loads; `metrics` reads a run directory whose parameter file no
// longer resolves with a warning instead of failing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/run_harness.hpp"
#include "adcs/daemon/run_config.hpp"

namespace {
namespace fs = std::filesystem;
namespace b = adcs::bench;

const fs::path kSource = ADCS_SOURCE_DIR;
constexpr std::string_view kMark = "# [adcs-bench run] ";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void spit(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}
fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("adcs_bench_scopy_{}_{}", name, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
// The copy without its provenance header lines.
std::string body(const std::string& copy) {
  std::string s = copy;
  while (s.rfind(kMark, 0) == 0) s.erase(0, s.find('\n') + 1);
  return s;
}
std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
}  // namespace

// The shipped nominal scenario: byte-identical except the one value; the copy loads with the strict
// scenario loader after the run directory has been moved away from config/.
TEST(BenchRunScenarioCopy, ShippedScenarioBecomesSelfContained) {
  const fs::path dir = freshDir("shipped");
  const fs::path original = kSource / "config/scenarios/jnanam-nominal.toml";
  auto copy = b::writeRunScenarioCopy(original, dir / "run");
  ASSERT_FALSE(copy.has_value()) << "the run directory must exist first";
  fs::create_directories(dir / "run");
  copy = b::writeRunScenarioCopy(original, dir / "run");
  ASSERT_TRUE(copy.has_value()) << copy.error();
  ASSERT_EQ(copy->rewritten.size(), 1u);
  EXPECT_EQ(copy->rewritten[0].key, "flight.parameters_file");
  EXPECT_EQ(copy->rewritten[0].original, "../flight/jnanam.toml");
  ASSERT_TRUE(copy->parametersFile.has_value());
  EXPECT_EQ(*copy->parametersFile, dir / "run" / "flight-parameters.toml");
  EXPECT_EQ(slurp(dir / "run" / "flight-parameters.toml"), slurp(kSource / "config/flight/jnanam.toml"));
  EXPECT_FALSE(fs::exists(dir / "run" / "spacecraft.toml")) << "[spacecraft] name is not a path";

  const std::string text = slurp(dir / "run" / "scenario.toml");
  EXPECT_EQ(body(text), replaceOnce(slurp(original), "\"../flight/jnanam.toml\"", "\"flight-parameters.toml\""))
      << "comments and every other byte kept";
  EXPECT_NE(text.find(fs::canonical(original).string()), std::string::npos) << "provenance names the original";
  EXPECT_NE(text.find(fs::canonical(kSource / "config/flight/jnanam.toml").string()), std::string::npos);

  fs::rename(dir / "run", dir / "elsewhere");
  auto tables = adcs::daemon::loadScenarioTables(dir / "elsewhere" / "scenario.toml");
  ASSERT_TRUE(tables.has_value()) << tables.error().message;
  EXPECT_EQ(tables->flight.parametersFile, "flight-parameters.toml");
  EXPECT_EQ(tables->run.metricsStart_s, 5668.0);
}

// Value forms toml++ places differently: a dotted key with an escape and a trailing comment, an
// inline table with a literal string after non-ASCII text on the same line (toml++ counts columns in
// code points), an absolute path.
TEST(BenchRunScenarioCopy, RewritesEveryValueFormAndKeepsTheRest) {
  const fs::path dir = freshDir("forms");
  spit(dir / "in" / "p\xC3\xA4rams" / "flight.toml", "control.law = 1\n");
  spit(dir / "abs" / "craft.toml", "[mass]\nkg = 2.6\n");
  const std::string scenario = fmt::format(
      "seed = 7\n"
      "flight.parameters_file = \"p\\u00E4rams/flight.t\\u006Fml\"   # escaped, same line comment\n"
      "flight.orbit_frame = 'pegasus'\n"
      "spacecraft = {{ \"n\xC3\xB6te\" = \"\xC3\xA9t\xC3\xA9\", file = '{}', x = 1 }}\n"
      "[run]\nduration_s = 10.0   # stays\n",
      (dir / "abs" / "craft.toml").string());
  spit(dir / "in" / "s.toml", scenario);
  fs::create_directories(dir / "run");
  auto copy = b::writeRunScenarioCopy(dir / "in" / "s.toml", dir / "run");
  // "nöte" and x are not keys the plant accepts, but the copier only rewrites paths: the loaders judge the rest.
  ASSERT_TRUE(copy.has_value()) << copy.error();
  ASSERT_EQ(copy->rewritten.size(), 2u);
  EXPECT_EQ(copy->rewritten[0].original, "p\xC3\xA4rams/flight.toml");
  EXPECT_EQ(copy->rewritten[1].key, "spacecraft.file");
  const std::string expected = fmt::format(
      "seed = 7\n"
      "flight.parameters_file = \"flight-parameters.toml\"   # escaped, same line comment\n"
      "flight.orbit_frame = 'pegasus'\n"
      "spacecraft = {{ \"n\xC3\xB6te\" = \"\xC3\xA9t\xC3\xA9\", file = \"spacecraft.toml\", x = 1 }}\n"
      "[run]\nduration_s = 10.0   # stays\n");
  EXPECT_EQ(body(slurp(dir / "run" / "scenario.toml")), expected);
  EXPECT_EQ(slurp(dir / "run" / "flight-parameters.toml"), "control.law = 1\n");
  EXPECT_EQ(slurp(dir / "run" / "spacecraft.toml"), "[mass]\nkg = 2.6\n");
}

TEST(BenchRunScenarioCopy, AMissingReferencedFileIsAnErrorNamingKeyAndPath) {
  const fs::path dir = freshDir("missing");
  spit(dir / "s.toml", "[run]\nduration_s = 1.0\n[spacecraft]\nfile = \"nowhere.toml\"\n");
  fs::create_directories(dir / "run");
  auto copy = b::writeRunScenarioCopy(dir / "s.toml", dir / "run");
  ASSERT_FALSE(copy.has_value());
  EXPECT_NE(copy.error().find("spacecraft.file: no such file"), std::string::npos) << copy.error();
  EXPECT_NE(copy.error().find("nowhere.toml"), std::string::npos) << copy.error();
  EXPECT_FALSE(fs::exists(dir / "run" / "scenario.toml"));
}

// `adcs-bench run RUN/scenario.toml --out RUN`: same body, the parameter file still there; a stale copy
// that this scenario no longer names is removed.
TEST(BenchRunScenarioCopy, CopyingACopyIntoItsOwnDirectoryIsIdempotent) {
  const fs::path dir = freshDir("again");
  fs::create_directories(dir / "run");
  ASSERT_TRUE(b::writeRunScenarioCopy(kSource / "config/scenarios/jnanam-nominal.toml", dir / "run").has_value());
  spit(dir / "run" / "spacecraft.toml", "stale\n");
  const std::string first = slurp(dir / "run" / "scenario.toml");
  auto again = b::writeRunScenarioCopy(dir / "run" / "scenario.toml", dir / "run");
  ASSERT_TRUE(again.has_value()) << again.error();
  const std::string second = slurp(dir / "run" / "scenario.toml");
  EXPECT_EQ(body(second), body(first));
  EXPECT_EQ(second.find(kMark), 0u);
  const auto header = second.find("The scenario as run");
  ASSERT_NE(header, std::string::npos);
  EXPECT_EQ(second.find("The scenario as run", header + 1), std::string::npos) << "one header, not two";
  EXPECT_EQ(slurp(dir / "run" / "flight-parameters.toml"), slurp(kSource / "config/flight/jnanam.toml"));
  EXPECT_FALSE(fs::exists(dir / "run" / "spacecraft.toml"));
}

// A run directory written before the copies (the scenario copied verbatim): the strict loader fails on
// the parameter file, the run-directory loader warns and gives the tables; other errors still fail.
TEST(BenchRunScenarioCopy, RunDirectoryLoaderWarnsAboutAnUnresolvedParameterFile) {
  const fs::path dir = freshDir("old") / "run";  // "../flight/jnanam.toml" is then in the fresh directory: absent
  fs::create_directories(dir);
  fs::copy_file(kSource / "config/scenarios/jnanam-nominal.toml", dir / "scenario.toml");
  ASSERT_FALSE(adcs::daemon::loadScenarioTables(dir / "scenario.toml").has_value());
  std::vector<std::string> warnings;
  auto tables = b::loadRunScenarioTables(dir / "scenario.toml", warnings);
  ASSERT_TRUE(tables.has_value()) << tables.error();
  EXPECT_EQ(tables->run.metricsStart_s, 5668.0);
  EXPECT_EQ(tables->flight.orbitFrame, adcs::daemon::OrbitFrameConvention::Jnanam);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("flight.parameters_file: no such file"), std::string::npos) << warnings[0];

  warnings.clear();
  spit(dir / "bad.toml", "[run]\nduration_s = 5.0\n[flight]\norbit_frame = \"lvlh\"\nparameters_file = \"x.toml\"\n");
  auto bad = b::loadRunScenarioTables(dir / "bad.toml", warnings);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().find("flight.orbit_frame"), std::string::npos) << bad.error();
}
