// `adcs-bench metrics RUN_DIR`: JNANAM "Error Metric" (AKE, APE, MKE, MPE, RKE, RPE, DPE; sunlit and eclipse;
// bootstrap confidence intervals) into metrics.json and one CSV per series.
#include "adcs/bench/tools/metrics_tool.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "adcs/bench/tools/error_metric.hpp"
#include "adcs/bench/json_writer.hpp"
#include "adcs/bench/tools/json_merge.hpp"
#include "adcs/bench/tools/run_data.hpp"
#include "adcs/bench/tools/tool_registry.hpp"

namespace adcs::bench::tools {
namespace fs = std::filesystem;

namespace {

constexpr double kInf = 1e300;

struct ClassStats {
  std::array<Stats, 4> c;  // angle, x, y, z
};
using MetricStats = std::array<ClassStats, 3>;  // all, sunlit, eclipse

template <typename Row, typename Get, typename Sunlit>
MetricStats statsOf(const std::vector<Row>& rows, Get get, Sunlit sunlit, const BootstrapOptions& b) {
  MetricStats m;
  for (int cls = 0; cls < 3; ++cls) {
    std::array<std::vector<double>, 4> v;
    for (const auto& r : rows) {
      if (!inClass(static_cast<Illumination>(cls), sunlit(r))) continue;
      const Components c = get(r);
      for (std::size_t i = 0; i < 4; ++i) v[i].push_back(c[i]);
    }
    for (std::size_t i = 0; i < 4; ++i) m[static_cast<std::size_t>(cls)].c[i] = describe(v[i], b);
  }
  return m;
}

Json statsJson(const Stats& s) {
  if (s.n == 0) return Json{{"n", 0}};
  return Json{{"n", s.n},           {"mean_abs_deg", s.meanAbs}, {"ci_low_deg", s.ciLow}, {"ci_high_deg", s.ciHigh},
              {"p95_abs_deg", s.p95Abs}, {"max_abs_deg", s.maxAbs},   {"rms_deg", s.rms}};
}

Json metricJson(const MetricStats& m) {
  Json out = Json::object();
  for (std::size_t cls = 0; cls < 3; ++cls) {
    Json& c = out[kIlluminationNames[cls]];
    c = Json::object();
    for (std::size_t i = 0; i < 4; ++i) c[kComponentNames[i]] = statsJson(m[cls].c[i]);
  }
  return out;
}

std::string csvComponents(const Components& c) { return fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}", c[0], c[1], c[2], c[3]); }

tl::expected<void, std::string> writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  if (!f) return tl::make_unexpected(fmt::format("cannot write {}", p.string()));
  f << text;
  if (!f) return tl::make_unexpected(fmt::format("write error on {}", p.string()));
  return {};
}

std::string instantaneousCsv(const std::vector<ErrorSample>& s) {
  std::string out = "t_s,sunlit,angle_deg,x_deg,y_deg,z_deg\n";
  for (const auto& x : s) out += fmt::format("{:.3f},{},{}\n", x.t_s, x.sunlit ? 1 : 0, csvComponents(componentsDeg(x.e_rad)));
  return out;
}

std::string windowCsv(const std::array<std::vector<WindowValue>, 3>& w) {
  std::string out = "class,start_s,end_s,samples,sunlit_fraction,angle_deg,x_deg,y_deg,z_deg\n";
  for (std::size_t cls = 0; cls < 3; ++cls) {
    for (const auto& v : w[cls]) {
      out += fmt::format("{},{:.3f},{:.3f},{},{:.4f},{}\n", kIlluminationNames[cls], v.start_s, v.end_s, v.samples,
                         v.sunlitFraction, csvComponents(v.mean_deg));
    }
  }
  return out;
}

std::string relativeCsv(const std::vector<RelativeSample>& r) {
  std::string out = "t_s,sunlit,angle_deg,x_deg,y_deg,z_deg\n";
  for (const auto& x : r) out += fmt::format("{:.3f},{},{}\n", x.t_s, x.sunlit ? 1 : 0, csvComponents(x.rel_deg));
  return out;
}

std::string driftCsv(const std::array<std::vector<DriftValue>, 3>& d) {
  std::string out = "class,start_s,end_s,angle_deg,x_deg,y_deg,z_deg\n";
  for (std::size_t cls = 0; cls < 3; ++cls) {
    for (const auto& v : d[cls]) {
      out += fmt::format("{},{:.3f},{:.3f},{}\n", kIlluminationNames[cls], v.start_s, v.end_s, csvComponents(v.drift_deg));
    }
  }
  return out;
}

std::string telemetryCsv(const BusTelemetry& b) {
  std::string out =
      "t_s,sync,mode,eclipse,estimate_valid,control_active,q_est_w,q_est_x,q_est_y,q_est_z,omega_est_x,omega_est_y,"
      "omega_est_z,gyro_bias_x,gyro_bias_y,gyro_bias_z,att_err_x,att_err_y,att_err_z,duty_x,duty_y,duty_z,"
      "res_dipole_x,res_dipole_y,res_dipole_z,res_dipole_sigma,res_estimation_enabled,res_estimate_active\n";
  const auto nan = std::nan("");
  for (const auto& r : b.cycles) {
    auto q = r.haveAttitude ? r.q_BI_est : std::array<double, 4>{nan, nan, nan, nan};
    auto w = r.haveRate ? r.omega_BI_B_est : std::array<double, 3>{nan, nan, nan};
    auto bias = r.haveBias ? r.gyroBias_B_radps : std::array<double, 3>{nan, nan, nan};
    auto err = r.haveAttitudeError ? r.attitudeError_B_rad : std::array<double, 3>{nan, nan, nan};
    auto duty = r.haveDuty ? r.duty : std::array<double, 3>{nan, nan, nan};
    // The residual dipole comes at 1 Hz (0x3D0): nan in the other cycles, its flags too.
    const bool rd = r.haveResidualDipole;
    auto res = rd ? r.residualDipole_B_Am2 : std::array<double, 3>{nan, nan, nan};
    const double resSigma = rd ? r.residualDipoleSigma_Am2 : nan;
    const double resEnabled = rd ? (r.residualEstimationEnabled ? 1.0 : 0.0) : nan;
    const double resActive = rd ? (r.residualEstimateActive ? 1.0 : 0.0) : nan;
    out += fmt::format("{:.3f},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4f},{:.4f},{:.4f},"
                       "{:.5f},{:.5f},{:.5f},{:.4f},{},{}\n",
                       r.t_s, r.syncCounter, r.mode, r.eclipse ? 1 : 0, r.estimateValid ? 1 : 0, r.controlActive ? 1 : 0,
                       q[0], q[1], q[2], q[3], w[0], w[1], w[2], bias[0], bias[1], bias[2], err[0], err[1], err[2],
                       duty[0], duty[1], duty[2], res[0], res[1], res[2], resSigma, resEnabled, resActive);
  }
  return out;
}

std::vector<ErrorSample> inWindow(const std::vector<ErrorSample>& s, double a, double b) {
  std::vector<ErrorSample> out;
  for (const auto& x : s) {
    if (x.t_s >= a && x.t_s <= b) out.push_back(x);
  }
  return out;
}

std::string tableRows(const char* name, const MetricStats& m) {
  std::string out;
  for (std::size_t cls = 0; cls < 3; ++cls) {
    const auto& c = m[cls].c;
    if (c[0].n == 0) {
      out += fmt::format("{:<4} {:<8} {:>7}   (no samples)\n", name, kIlluminationNames[cls], 0);
      continue;
    }
    out += fmt::format("{:<4} {:<8} {:>7} {:>9.4f} [{:.4f}, {:.4f}] {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f}\n", name,
                       kIlluminationNames[cls], c[0].n, c[0].meanAbs, c[0].ciLow, c[0].ciHigh, c[0].p95Abs,
                       c[1].meanAbs, c[2].meanAbs, c[3].meanAbs);
  }
  return out;
}

}  // namespace

tl::expected<MetricsToolResult, std::string> runErrorMetric(const std::string& runDir, const MetricsToolOptions& o) {
  const fs::path dir(runDir);
  if (!fs::is_directory(dir)) return tl::make_unexpected(fmt::format("{} is not a run directory", runDir));
  auto keys = readScenarioKeys((dir / "scenario.toml").string());
  if (!keys) return tl::make_unexpected(keys.error());
  auto truth = readCsv((dir / "truth.csv").string());
  if (!truth) return tl::make_unexpected(truth.error());
  BusTelemetry bus;
  if (fs::exists(dir / "bus.log")) {
    auto b = readBusTelemetry((dir / "bus.log").string());
    if (!b) return tl::make_unexpected(b.error());
    bus = std::move(*b);
  }
  const OrbitFrame frame = o.frame.value_or(keys->frame);
  auto series = errorSeries(*truth, bus, frame, o.maxEstimateAge_s);
  if (!series) return tl::make_unexpected(series.error());
  if (series->performance.empty()) return tl::make_unexpected(fmt::format("{}/truth.csv has no samples", runDir));

  // Evaluation window: the command line, else the scenario's (as the harness computes it), else the whole run.
  double start = keys->metricsStart_s;
  if (keys->metricsFromNominal) start = series->nominalEntry_s ? *series->nominalEntry_s + keys->metricsStart_s : kInf;
  if (o.start_s) start = *o.start_s;
  double end = o.end_s.value_or(keys->metricsEnd_s.value_or(kInf));
  end = std::min(end, series->performance.back().t_s);

  const double h = sampleSpacing(series->performance);
  BootstrapOptions inst{o.resamples, o.seed, 1, o.confidence};
  if (h > 0.0) inst.blockLength = static_cast<std::size_t>(std::max(1.0, std::round(o.block_s / h)));
  const BootstrapOptions win{o.resamples, o.seed, 1, o.confidence};  // window means: 500 s apart, iid bootstrap

  const auto ape = inWindow(series->performance, start, end);
  const auto ake = inWindow(series->knowledge, start, end);
  const WindowOptions wm{o.meanWindow_s, start, end, 0.5};
  const WindowOptions wd{o.driftWindow_s, start, end, 0.5};
  std::array<std::vector<WindowValue>, 3> mpe, mke;
  std::array<std::vector<DriftValue>, 3> dpe;
  for (std::size_t cls = 0; cls < 3; ++cls) {
    const auto c = static_cast<Illumination>(cls);
    mpe[cls] = windowMeans(series->performance, c, wm);
    mke[cls] = windowMeans(series->knowledge, c, wm);
    dpe[cls] = driftErrors(series->performance, c, wd);
  }
  const auto rpe = relativeErrors(series->performance, wm);
  const auto rke = relativeErrors(series->knowledge, wm);

  auto instGet = [](const ErrorSample& s) { return componentsDeg(s.e_rad); };
  auto instSun = [](const ErrorSample& s) { return s.sunlit; };
  auto relGet = [](const RelativeSample& s) { return s.rel_deg; };
  auto relSun = [](const RelativeSample& s) { return s.sunlit; };
  // Window metrics are classed already (the class's own samples): take all rows of that class's list.
  auto windowStats = [&](const std::array<std::vector<WindowValue>, 3>& w) {
    MetricStats m;
    for (std::size_t cls = 0; cls < 3; ++cls) {
      std::array<std::vector<double>, 4> v;
      for (const auto& x : w[cls]) {
        for (std::size_t i = 0; i < 4; ++i) v[i].push_back(x.mean_deg[i]);
      }
      for (std::size_t i = 0; i < 4; ++i) m[cls].c[i] = describe(v[i], win);
    }
    return m;
  };
  auto driftStats = [&](const std::array<std::vector<DriftValue>, 3>& d) {
    MetricStats m;
    for (std::size_t cls = 0; cls < 3; ++cls) {
      std::array<std::vector<double>, 4> v;
      for (const auto& x : d[cls]) {
        for (std::size_t i = 0; i < 4; ++i) v[i].push_back(x.drift_deg[i]);
      }
      for (std::size_t i = 0; i < 4; ++i) m[cls].c[i] = describe(v[i], win);
    }
    return m;
  };
  const MetricStats sApe = statsOf(ape, instGet, instSun, inst);
  const MetricStats sAke = statsOf(ake, instGet, instSun, inst);
  const MetricStats sMpe = windowStats(mpe);
  const MetricStats sMke = windowStats(mke);
  const MetricStats sRpe = statsOf(rpe, relGet, relSun, inst);
  const MetricStats sRke = statsOf(rke, relGet, relSun, inst);
  const MetricStats sDpe = driftStats(dpe);

  MetricsToolResult r;
  r.start_s = start;
  r.end_s = end;
  Json j = Json::object();
  j["definition"] =
      "JNANAM 'Error Metric': e_p = rotvec(q_true*conj(q_ref)), e_k = rotvec(q_true*conj(q_est)), body axes; "
      "components: angle = |e|, x/y/z signed; statistics over |value|; MKE/MPE/RKE/RPE over consecutive "
      "mean windows, DPE = difference of adjacent drift-window means; docs/bench.md";
  j["orbit_frame"] = frame == OrbitFrame::Jnanam ? "jnanam" : "pegasus";
  j["evaluation"] = Json{{"start_s", start >= kInf ? std::nan("") : start}, {"end_s", end}};
  j["mean_window_s"] = o.meanWindow_s;
  j["drift_window_s"] = o.driftWindow_s;
  j["bootstrap"] = Json{{"method", "circular moving-block, percentile interval of the mean |value|"},
                        {"resamples", o.resamples},
                        {"seed", o.seed},
                        {"block_s", o.block_s},
                        {"block_samples", inst.blockLength},
                        {"confidence", o.confidence}};
  const std::pair<const char*, const MetricStats*> all[] = {{"ape", &sApe}, {"ake", &sAke}, {"mpe", &sMpe}, {"mke", &sMke},
                                                            {"rpe", &sRpe}, {"rke", &sRke}, {"dpe", &sDpe}};
  for (const auto& [name, m] : all) j[name] = metricJson(*m);
  r.json = dumpJson(j);

  r.table = fmt::format("error metric over [{:.1f}, {:.1f}] s ({} frame); |value| in deg, 95 % bootstrap CI of the mean\n",
                        start >= kInf ? std::nan("") : start, end, frame == OrbitFrame::Jnanam ? "jnanam" : "pegasus");
  r.table += fmt::format("{:<4} {:<8} {:>7} {:>9} {:>20} {:>9} {:>9} {:>9} {:>9}\n", "", "class", "n", "angle", "CI", "p95",
                         "x", "y", "z");
  for (const auto& [name, m] : all) r.table += tableRows(name, *m);

  if (o.writeFiles) {
    const fs::path md = dir / "metrics";
    std::error_code ec;
    fs::create_directories(md, ec);
    if (ec) return tl::make_unexpected(fmt::format("cannot create {}: {}", md.string(), ec.message()));
    const std::pair<const char*, std::string> files[] = {
        {"ape.csv", instantaneousCsv(series->performance)}, {"ake.csv", instantaneousCsv(series->knowledge)},
        {"mpe.csv", windowCsv(mpe)},                        {"mke.csv", windowCsv(mke)},
        {"rpe.csv", relativeCsv(rpe)},                      {"rke.csv", relativeCsv(rke)},
        {"dpe.csv", driftCsv(dpe)},                         {"telemetry.csv", telemetryCsv(bus)}};
    for (const auto& [name, text] : files) {
      if (auto w = writeText(md / name, text); !w) return tl::make_unexpected(w.error());
    }
    std::string existing;
    if (std::ifstream f(dir / "metrics.json"); f) {
      std::stringstream ss;
      ss << f.rdbuf();
      existing = ss.str();
    }
    auto merged = mergeTopLevelMember(existing, "error_metric", r.json);
    if (!merged) return tl::make_unexpected(merged.error());
    if (auto w = writeText(dir / "metrics.json", *merged); !w) return tl::make_unexpected(w.error());
  }
  return r;
}

void addMetricsCommand(CLI::App& app, ToolRegistry& reg) {
  auto opt = std::make_shared<MetricsToolOptions>();
  auto dir = std::make_shared<std::string>();
  auto frame = std::make_shared<std::string>();
  auto start = std::make_shared<double>(std::nan(""));
  auto end = std::make_shared<double>(std::nan(""));
  auto quiet = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("metrics", "JNANAM 'Error Metric' of a run directory: AKE, APE, MKE, MPE, RKE, RPE, DPE, "
                                            "sunlit/eclipse, bootstrap CIs -> metrics.json + metrics/*.csv");
  sub->footer(
      "Examples:\n"
      "  adcs-bench metrics runs/jnanam-nominal-20260101T000000Z\n"
      "  adcs-bench metrics RUN --start 5550 --seed 7 --resamples 2000\n"
      "  adcs-bench metrics RUN --frame pegasus --block-s 200\n"
      "Writes RUN/metrics/{ape,ake,mpe,mke,rpe,rke,dpe,telemetry}.csv and the member \"error_metric\" of\n"
      "RUN/metrics.json (the harness's other members are kept). Same seed -> same confidence intervals.");
  sub->add_option("dir", *dir, "run directory (truth.csv, bus.log, optional scenario.toml)")->required();
  sub->add_option("--frame", *frame, "orbit frame of the nadir profile: jnanam|pegasus (default: scenario's [flight])")
      ->check(CLI::IsMember({"jnanam", "pegasus"}));
  sub->add_option("--start", *start, "evaluation window start [s] (default: scenario's [run] window)");
  sub->add_option("--end", *end, "evaluation window end [s]");
  sub->add_option("--mean-window", opt->meanWindow_s, "MKE/MPE/RKE/RPE window [s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--drift-window", opt->driftWindow_s, "DPE windows dt1 = dt2 [s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--resamples", opt->resamples, "bootstrap resamples")->capture_default_str();
  sub->add_option("--seed", opt->seed, "bootstrap seed")->capture_default_str();
  sub->add_option("--block-s", opt->block_s, "moving-block length of the instantaneous series [s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--confidence", opt->confidence, "confidence level")->capture_default_str()->check(CLI::Range(0.5, 0.999));
  sub->add_flag("--quiet", *quiet, "no table on stdout");
  reg.add(sub, [=]() -> int {
    MetricsToolOptions o = *opt;
    if (*frame == "jnanam") o.frame = OrbitFrame::Jnanam;
    if (*frame == "pegasus") o.frame = OrbitFrame::Pegasus;
    if (!std::isnan(*start)) o.start_s = *start;
    if (!std::isnan(*end)) o.end_s = *end;
    auto r = runErrorMetric(*dir, o);
    if (!r) {
      std::fprintf(stderr, "adcs-bench metrics: %s\n", r.error().c_str());
      return 1;
    }
    if (!*quiet) std::fputs(r->table.c_str(), stdout);
    std::fprintf(stderr, "adcs-bench metrics: wrote %s/metrics.json (error_metric) and %s/metrics/*.csv\n", dir->c_str(),
                 dir->c_str());
    return 0;
  });
}

}  // namespace adcs::bench::tools
