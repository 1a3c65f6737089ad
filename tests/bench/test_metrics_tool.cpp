// `metrics RUN_DIR` end to end on a synthetic run directory with known errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "adcs/bench/tools/metrics_tool.hpp"
#include "adcs/bench/tools/run_data.hpp"
#include "synthetic_run.hpp"

namespace fs = std::filesystem;
namespace t = adcs::bench::tools;

namespace {
fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("adcs_bench_tools_{}_{}", name, ::getpid());
  fs::remove_all(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
// The number after "key": in text, after position `from`.
double numberAfter(const std::string& text, const std::string& key, std::size_t from = 0) {
  const auto k = text.find("\"" + key + "\": ", from);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + k + key.size() + 4, nullptr);
}
}  // namespace

TEST(BenchMetricsTool, KnownPerformanceAndKnowledgeErrorsAreRecovered) {
  const auto dir = freshDir("known");
  synth::write(dir, {});
  t::MetricsToolOptions o;
  o.resamples = 200;
  auto r = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(r) << r.error();

  auto truth = t::readCsv((dir / "truth.csv").string());
  ASSERT_TRUE(truth);
  auto bus = t::readBusTelemetry((dir / "bus.log").string());
  ASSERT_TRUE(bus) << bus.error();
  EXPECT_EQ(bus->syncs, 30000u);
  auto s = t::errorSeries(*truth, *bus, adcs::bench::OrbitFrame::Jnanam);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->performance.size(), 3000u);
  ASSERT_EQ(s->knowledge.size(), 3000u);
  ASSERT_TRUE(s->nominalEntry_s);
  EXPECT_NEAR(*s->nominalEntry_s, 100.0, 1e-9);
  // e_p: x = 2 deg sunlit / 6 deg eclipse, y = -1 deg (exactly as constructed; truth written to 1e-12).
  for (const auto& x : s->performance) {
    const auto c = t::componentsDeg(x.e_rad);
    ASSERT_NEAR(c[1], x.sunlit ? 2.0 : 6.0, 1e-6) << x.t_s;
    ASSERT_NEAR(c[2], -1.0, 1e-6);
  }
  // e_k = (0.3, -0.2, 0.1) deg up to the wire's quaternion resolution (1/32767 per component ~ 0.0035 deg).
  for (const auto& x : s->knowledge) {
    const auto c = t::componentsDeg(x.e_rad);
    ASSERT_NEAR(c[1], 0.3, 0.01);
    ASSERT_NEAR(c[2], -0.2, 0.01);
    ASSERT_NEAR(c[3], 0.1, 0.01);
  }

  const std::string m = slurp(dir / "metrics.json");
  // The harness's members are kept.
  EXPECT_NE(m.find("\"scenario\": \"synthetic\""), std::string::npos);
  EXPECT_NE(m.find("\"ape_mean_deg\": 1.0"), std::string::npos);
  const auto em = m.find("\"error_metric\"");
  ASSERT_NE(em, std::string::npos);
  // APE x: sunlit 2, eclipse 6; per class object order all, sunlit, eclipse; components angle, x, y, z.
  const auto ape = m.find("\"ape\"", em);
  const auto apeSun = m.find("\"sunlit\"", ape);
  const auto apeEcl = m.find("\"eclipse\"", ape);
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"x\"", apeSun)), 2.0, 1e-6);
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"x\"", apeEcl)), 6.0, 1e-6);
  EXPECT_NEAR(numberAfter(m, "n", apeSun), 1800.0, 0.0);
  EXPECT_NEAR(numberAfter(m, "n", apeEcl), 1200.0, 0.0);
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"angle\"", apeSun)), std::hypot(2.0, 1.0), 1e-6);
  // MPE sunlit x: windows [0,500) [500,1000) fully sunlit, [1000,1500) 40 % sunlit and [2000,2500) 20 %
  // sunlit (both dropped: under 50 % coverage), [2500,3000) sunlit -> 3 windows, each mean 2.
  const auto mpe = m.find("\"mpe\"", em);
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"x\"", m.find("\"sunlit\"", mpe))), 2.0, 1e-6);
  EXPECT_NEAR(numberAfter(m, "n", m.find("\"sunlit\"", mpe)), 3.0, 0.0);
  // RPE of a series constant within each class: the windows that straddle the eclipse boundary give
  // |RPE_x| = 6 - mean; a constant-illumination window gives 0. DPE of the same: nonzero only across it.
  const auto rpe = m.find("\"rpe\"", em);
  EXPECT_GT(numberAfter(m, "max_abs_deg", m.find("\"x\"", rpe)), 0.5);
  const auto ake = m.find("\"ake\"", em);
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"x\"", ake)), 0.3, 0.01);

  // CSVs: one per series with the expected rows.
  const auto apeCsv = slurp(dir / "metrics" / "ape.csv");
  EXPECT_EQ(std::count(apeCsv.begin(), apeCsv.end(), '\n'), 3001);
  EXPECT_EQ(apeCsv.substr(0, apeCsv.find('\n')), "t_s,sunlit,angle_deg,x_deg,y_deg,z_deg");
  for (const char* f : {"ake.csv", "mpe.csv", "mke.csv", "rpe.csv", "rke.csv", "dpe.csv", "telemetry.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "metrics" / f)) << f;
  }
  fs::remove_all(dir);
}

TEST(BenchMetricsTool, SameSeedSameResultAndRerunIsIdempotent) {
  const auto dir = freshDir("seed");
  synth::Spec sp;
  sp.duration_s = 1200;
  sp.perf = [](double ts, bool) { return adcs::bench::Vec3{1.0 + std::sin(ts / 37.0), 0.2 * std::cos(ts / 11.0), 0.0}; };
  synth::write(dir, sp);
  t::MetricsToolOptions o;
  o.resamples = 300;
  o.seed = 9;
  auto a = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(a);
  const std::string first = slurp(dir / "metrics.json");
  auto b = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(b);
  EXPECT_EQ(a->json, b->json);
  EXPECT_EQ(slurp(dir / "metrics.json"), first);  // merge replaces, never duplicates
  o.seed = 10;
  auto c = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(c);
  EXPECT_NE(a->json, c->json);  // only the bootstrap intervals differ
  fs::remove_all(dir);
}

TEST(BenchMetricsTool, ScenarioWindowFromNominalAndPegasusFrame) {
  const auto dir = freshDir("scenario");
  synth::Spec sp;
  sp.duration_s = 1000;
  sp.writeScenario = true;
  sp.scenarioText = "[run]\nduration_s = 1000.0\nmetrics_from_nominal = true\nmetrics_start_s = 50.0\n[flight]\norbit_frame = \"jnanam\"\n";
  synth::write(dir, sp);
  auto r = t::runErrorMetric(dir.string(), {});
  ASSERT_TRUE(r) << r.error();
  EXPECT_NEAR(r->start_s, 150.0, 1e-9);  // Nominal at 100 s on the bus + 50 s
  EXPECT_NEAR(r->end_s, 999.0, 1e-9);
  // The Pegasus frame is a different reference: the same truth gives a different (large) APE.
  t::MetricsToolOptions o;
  o.frame = adcs::bench::OrbitFrame::Pegasus;
  o.writeFiles = false;
  auto pg = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(pg);
  EXPECT_NE(pg->json.find("\"orbit_frame\": \"pegasus\""), std::string::npos);
  EXPECT_NE(pg->json, r->json);
  fs::remove_all(dir);
}

TEST(BenchMetricsTool, MissingFilesAndColumnsAreClearErrors) {
  const auto dir = freshDir("missing");
  fs::create_directories(dir);
  auto r = t::runErrorMetric(dir.string(), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("truth.csv"), std::string::npos);
  std::ofstream(dir / "truth.csv") << "t_s,q_BI_w\n0,1\n";
  r = t::runErrorMetric(dir.string(), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no column 'q_BI_x'"), std::string::npos);
  EXPECT_FALSE(t::runErrorMetric((dir / "nope").string(), {}));
  fs::remove_all(dir);
}

TEST(BenchMetricsTool, CommandLineRunsAndHasHelpWithExamples) {
  const auto dir = freshDir("cli");
  synth::Spec sp;
  sp.duration_s = 600;
  synth::write(dir, sp);
  const std::string exe = ADCS_BENCH_TOOLS_EXE;
  EXPECT_EQ(std::system((exe + " metrics --help | grep -q Examples").c_str()), 0);
  EXPECT_EQ(std::system((exe + " metrics " + dir.string() + " --resamples 50 --quiet").c_str()), 0);
  EXPECT_NE(slurp(dir / "metrics.json").find("\"error_metric\""), std::string::npos);
  EXPECT_NE(std::system((exe + " metrics " + (dir / "nope").string() + " 2>/dev/null").c_str()), 0);
  fs::remove_all(dir);
}

TEST(BenchMetricsTool, AxisMeansAgreeWithTheHarnessMetrics) {
  // The harness's computeMetrics (adcs/bench/metrics.hpp) and this tool define e_p the same way: the
  // per-axis mean |e_p| of each class must be identical on the same truth.
  const auto dir = freshDir("harness");
  synth::Spec sp;
  sp.duration_s = 2000;
  sp.perf = [](double ts, bool sunlit) {
    return adcs::bench::Vec3{(sunlit ? 3.0 : 9.0) * std::sin(ts / 70.0), 2.0 * std::cos(ts / 50.0), -0.5};
  };
  synth::write(dir, sp);
  auto truth = t::readCsv((dir / "truth.csv").string());
  ASSERT_TRUE(truth);
  adcs::bench::MetricsInput in;
  for (const auto& r : truth->rows) {
    adcs::bench::TruthSample s;
    s.t_s = r[0];
    s.q_BI = {r[1], r[2], r[3], r[4]};
    s.r_I_km = {r[8], r[9], r[10]};
    s.v_I_kmps = {r[11], r[12], r[13]};
    s.sunFraction = r[14];
    in.truth.push_back(s);
  }
  const auto h = adcs::bench::computeMetrics(in);
  t::MetricsToolOptions o;
  o.resamples = 10;
  o.writeFiles = false;
  auto r = t::runErrorMetric(dir.string(), o);
  ASSERT_TRUE(r);
  const auto& m = r->json;
  const auto ape = m.find("\"ape\"");
  const char* axes[] = {"\"x\"", "\"y\"", "\"z\""};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find(axes[i], m.find("\"sunlit\"", ape))), h.sunlit.apeAxisMean_deg[i], 1e-6);
    EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find(axes[i], m.find("\"eclipse\"", ape))), h.eclipse.apeAxisMean_deg[i], 1e-6);
  }
  EXPECT_NEAR(numberAfter(m, "mean_abs_deg", m.find("\"angle\"", m.find("\"sunlit\"", ape))), h.sunlit.apeAngleMean_deg, 1e-6);
  fs::remove_all(dir);
}
