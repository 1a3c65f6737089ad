#include "adcs/bench/campaign/tune.hpp"

#include "adcs/bench/host.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <unistd.h>

#include <toml++/toml.h>

#include "adcs/bench/campaign/dispersions.hpp"
#include "adcs/bench/campaign/executor.hpp"
#include "adcs/bench/campaign/nelder_mead.hpp"
#include "adcs/bench/campaign/run_summary.hpp"
#include "adcs/bench/json_writer.hpp"
#include "adcs/daemon/run_config.hpp"

namespace adcs::bench::campaign {
namespace fs = std::filesystem;

std::array<double, 6> gainValues(const Multipliers& m, const GainBases& b) {
  return {b.kp * m[0], b.kp * m[1], b.kp * m[2], b.kd * m[3], b.kd * m[4], b.kd * m[5]};
}

double penalisedObjective(double ape, const std::array<double, 3>& axis, double limit, double weight) {
  double excess = 0.0;
  for (const double a : axis) excess += std::max(0.0, a - limit);
  return ape + weight * excess;
}

tl::expected<void, std::string> writeGainParameterFile(const std::string& path, const std::string& baseFile,
                                                       const std::array<double, 6>& gains, const std::string& header) {
  toml::table root;
  if (!baseFile.empty()) {
    try {
      root = toml::parse_file(baseFile);
    } catch (const toml::parse_error& e) {
      return tl::unexpected(fmt::format("{}: {}", baseFile, e.description()));
    }
  }
  if (!root.get("control")) root.insert_or_assign("control", toml::table{});
  toml::table* control = root.get_as<toml::table>("control");
  if (control == nullptr) return tl::unexpected(baseFile + ": control is not a table");
  const char* axes[3] = {"x", "y", "z"};
  for (int g = 0; g < 2; ++g) {
    toml::table t;
    for (std::size_t i = 0; i < 3; ++i) t.insert_or_assign(axes[i], gains[static_cast<std::size_t>(3 * g) + i]);
    control->insert_or_assign(g == 0 ? "kp" : "kd", std::move(t));
  }
  std::ofstream out(path);
  if (!out) return tl::unexpected(fmt::format("cannot write {}", path));
  out << header << root << "\n";
  if (!out) return tl::unexpected(fmt::format("cannot write {}", path));
  return {};
}

namespace {

struct Evaluation {
  int index = 0;
  Multipliers m{};
  std::array<double, 6> gains{};
  bool ok = false;
  std::string reason;
  std::optional<double> ape;
  std::array<double, 3> axis{};
  double f = kFailedEvaluation;
  std::string runDir;
};

}  // namespace

int runTune(const TuneOptions& o) {
  auto tables = daemon::loadScenarioTables(o.scenario);
  if (!tables) {
    std::fprintf(stderr, "adcs-bench tune: %s\n", tables.error().message.c_str());
    return 2;
  }
  auto base = loadScenarioBase(o.scenario, spacecraftDirectory());
  if (!base) {
    std::fprintf(stderr, "adcs-bench tune: %s\n", base.error().c_str());
    return 2;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(o.lower[i] > 0.0 && o.upper[i] > o.lower[i])) {
      std::fprintf(stderr, "adcs-bench tune: bounds: need 0 < lower < upper for every multiplier (%s)\n", kGainParameters[i]);
      return 2;
    }
  }
  if (!(o.bases.kp > 0.0 && o.bases.kd > 0.0)) {
    std::fprintf(stderr, "adcs-bench tune: --kp-base and --kd-base must be > 0\n");
    return 2;
  }
  const double duration = o.duration_s.value_or(tables->run.duration_s);
  const double metricsStart = o.metricsStart_s.value_or(tables->run.metricsStart_s);
  if (!tables->run.metricsFromNominal && metricsStart >= duration) {
    std::fprintf(stderr, "adcs-bench tune: the evaluation window starts at %.1f s, after the end of the run (%.1f s): "
                 "give --metrics-start below --duration\n", metricsStart, duration);
    return 2;
  }
  Multipliers x0{};
  for (std::size_t i = 0; i < 6; ++i) {
    x0[i] = o.x0 ? (*o.x0)[i] : 0.5 * (o.lower[i] + o.upper[i]);
    if (!(x0[i] >= o.lower[i] && x0[i] <= o.upper[i])) {
      std::fprintf(stderr, "adcs-bench tune: --x0 %s = %g is outside [%g, %g]\n", kGainParameters[i], x0[i], o.lower[i], o.upper[i]);
      return 2;
    }
  }
  const std::string name = tables->run.name;
  const fs::path dir = fs::absolute(o.outDir.empty() ? fs::path("runs") / ("tune-" + name + "-" + utcStamp()) : fs::path(o.outDir))
                           .lexically_normal();
  std::error_code ec;
  fs::create_directories(dir / "evals", ec);
  if (ec) {
    std::fprintf(stderr, "adcs-bench tune: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  std::string baseParams;
  if (!tables->flight.parametersFile.empty()) {
    fs::path pf = tables->flight.parametersFile;
    if (pf.is_relative()) pf = fs::absolute(o.scenario).parent_path() / pf;
    baseParams = pf.lexically_normal().string();
  }

  // The gains tuned here are those of the JNANAM PD law (control.law = 0); another law ignores them.
  {
    double law = 0.0;
    if (!baseParams.empty()) {
      try {
        law = toml::parse_file(baseParams)["control"]["law"].value_or(0.0);
      } catch (const toml::parse_error&) {
      }
    }
    if (const auto it = tables->flight.parameters.find("control.law"); it != tables->flight.parameters.end()) law = it->second;
    if (law != 0.0) {
      std::fprintf(stderr, "adcs-bench tune: the scenario flies control.law = %g, not the PD law (0): control.kp/kd have no "
                   "effect there\n", law);
      return 2;
    }
  }
  PoolOptions pool = o.pool;
  pool.progress = o.executor.kind == ExecutorKind::Slurm && !o.quiet;  // Slurm: the array's task counts
  pool.label = "candidates";
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  std::vector<Evaluation> evals;
  std::map<Point, double> cache;  // identical points (projection onto a bound) run once
  bool interrupted = false;
  int batches = 0;

  const auto toMultipliers = [&](const Point& z) {
    Multipliers m{};
    for (std::size_t i = 0; i < 6; ++i) m[i] = std::clamp(std::exp(z[i]), o.lower[i], o.upper[i]);
    return m;
  };
  const BatchObjective objective = [&](const std::vector<Point>& pts) {
    std::vector<double> f(pts.size(), kFailedEvaluation);
    if (interrupted) return f;
    std::vector<RunJob> jobs;
    std::vector<std::size_t> jobEval;
    std::map<Point, std::size_t> batchIndex;
    for (const auto& z : pts) {
      if (cache.count(z) || batchIndex.count(z)) continue;
      Evaluation e;
      e.index = static_cast<int>(evals.size()) + 1;
      e.m = toMultipliers(z);
      e.gains = gainValues(e.m, o.bases);
      const std::string stem = fmt::format("eval-{:04}", e.index);
      const std::string scenarioPath = (dir / "evals" / (stem + ".toml")).string();
      e.runDir = (dir / "runs" / stem).string();
      RunScenarioOptions ro;
      ro.name = name + "-" + stem;
      ro.duration_s = o.duration_s;
      ro.metricsStart_s = o.metricsStart_s;
      ro.keepBaseSeed = true;
      for (std::size_t i = 0; i < 6; ++i) ro.flightParameters.emplace_back(kGainParameters[i], e.gains[i]);
      auto rs = makeRunScenario(*base, {}, {}, 0, ro, dir / "unused.toml");
      std::string header = fmt::format("# adcs-bench tune evaluation {}: multipliers Kp {} {} {}, Kd {} {} {} (Kp_base {:g}, Kd_base {:g})\n\n",
                                       e.index, e.m[0], e.m[1], e.m[2], e.m[3], e.m[4], e.m[5], o.bases.kp, o.bases.kd);
      if (!rs) {
        e.reason = rs.error();
      } else if (auto w = writeRunScenario(*rs, scenarioPath, dir / "unused.toml", header); !w) {
        e.reason = w.error();
      } else {
        jobs.push_back(RunJob{scenarioPath, e.runDir});
        jobEval.push_back(evals.size());
      }
      batchIndex[z] = evals.size();
      evals.push_back(e);
    }
    if (!jobs.empty()) {
      // One batch = one local pool pass or one Slurm job array (DIR/slurm/batch-NNN).
      const std::string batchDir = (dir / "slurm" / fmt::format("batch-{:03}", ++batches)).string();
      const auto res = executeJobs(jobs, pool, o.executor, batchDir, [&](std::size_t j, const JobOutcome& out) {
        Evaluation& e = evals[jobEval[j]];
        const std::string mp = (fs::path(e.runDir) / "metrics.json").string();
        auto m = fs::exists(mp) ? readRunMetricValues(mp) : tl::expected<RunMetricValues, std::string>(tl::unexpected(std::string("no metrics.json")));
        if (!out.ok()) {
          e.reason = out.started ? "adcs-bench run " + out.status.describe() : out.error;
          if (!out.note.empty()) e.reason += " (" + out.note + ")";
        } else if (!m) {
          e.reason = m.error();
        } else if (!m->values[2] || !m->apeSunlitAxis_deg[0] || !m->apeSunlitAxis_deg[1] || !m->apeSunlitAxis_deg[2]) {
          e.reason = "no sunlit APE (empty evaluation window)";
        } else {
          e.ok = true;
          e.ape = m->values[2];
          e.axis = {*m->apeSunlitAxis_deg[0], *m->apeSunlitAxis_deg[1], *m->apeSunlitAxis_deg[2]};
          e.f = penalisedObjective(*e.ape, e.axis, o.limit_deg, o.penaltyWeight);
        }
        if (o.keep == KeepFiles::None || (o.keep == KeepFiles::Failed && e.ok)) {
          std::error_code rm;
          fs::remove(fs::path(e.runDir) / "truth.csv", rm);
          fs::remove(fs::path(e.runDir) / "bus.log", rm);
        }
      });
      if (res.interrupted) interrupted = true;
    }
    for (const auto& [z, idx] : batchIndex) cache[z] = evals[idx].f;
    for (std::size_t k = 0; k < pts.size(); ++k) f[k] = cache.count(pts[k]) ? cache[pts[k]] : kFailedEvaluation;
    if (tty) {
      double best = kFailedEvaluation;
      for (const auto& e : evals) best = std::min(best, e.f);
      std::fprintf(stderr, "\r  tune: %zu simulations, best objective %.3f deg   ", evals.size(), best);
      std::fflush(stderr);
    }
    return f;
  };

  NelderMeadOptions nm;
  nm.maxEvaluations = o.maxEvaluations;
  nm.maxIterations = o.maxIterations;
  nm.fTolerance = o.fTolerance_deg;
  nm.xTolerance = o.xTolerance;
  nm.speculative = o.speculative;
  Point z0(6);
  for (std::size_t i = 0; i < 6; ++i) {
    nm.lower.push_back(std::log(o.lower[i]));
    nm.upper.push_back(std::log(o.upper[i]));
    nm.initialStep.push_back(o.initialStepFraction * (nm.upper[i] - nm.lower[i]));
    z0[i] = std::log(x0[i]);
  }
  if (!o.quiet) {
    std::fprintf(stderr, "adcs-bench tune: %s, %s over 6 gain multipliers, budget %d evaluations, %d jobs, directory %s\n",
                 name.c_str(), tuneOptimizerName(o.optimizer), o.maxEvaluations, o.pool.jobs, dir.c_str());
  }
  const NelderMeadResult res =
      o.optimizer == TuneOptimizer::BuiltinNelderMead ? nelderMead(objective, z0, nm) : minimiseNlopt(objective, z0, o.optimizer, nm);
  if (tty) std::fprintf(stderr, "\n");

  // The best evaluated candidate (the simplex's best vertex is one of them).
  const Evaluation* best = nullptr;
  for (const auto& e : evals) {
    if (e.ok && (best == nullptr || e.f < best->f)) best = &e;
  }
  const std::string paramsPath = o.paramsOut.empty() ? (dir / "tuned-gains.toml").string() : fs::absolute(o.paramsOut).string();
  const std::string tunedScenario = (dir / "tuned-scenario.toml").string();
  if (best != nullptr) {
    const std::string header = fmt::format(
        "# Flight parameters written by adcs-bench tune ({}), evaluation {} of {}:\n"
        "#   Kp = {:g} diag({:.6g}, {:.6g}, {:.6g}) N m, Kd = {:g} diag({:.6g}, {:.6g}, {:.6g}) N m s\n"
        "#   mean APE sunlit {:.4f} deg (axes {:.4f} {:.4f} {:.4f}), objective {:.4f}\n"
        "# Load with: adcs-fsw --params {}  (or [flight] parameters_file in a scenario)\n"
        "# Every other value comes from {}.\n\n",
        fs::absolute(o.scenario).lexically_normal().string(), best->index, evals.size(), o.bases.kp, best->m[0], best->m[1],
        best->m[2], o.bases.kd, best->m[3], best->m[4], best->m[5], *best->ape, best->axis[0], best->axis[1], best->axis[2],
        best->f, paramsPath, baseParams.empty() ? std::string("the flight library's defaults") : baseParams);
    if (auto w = writeGainParameterFile(paramsPath, baseParams, best->gains, header); !w) {
      std::fprintf(stderr, "adcs-bench tune: %s\n", w.error().c_str());
      return 2;
    }
    // The base scenario flying the tuned file (gain overrides of [flight.parameters] removed).
    toml::table sc = base->scenario;
    sc.erase("dispersions");
    if (!sc.get("flight")) sc.insert_or_assign("flight", toml::table{});
    toml::table* fl = sc.get_as<toml::table>("flight");
    fl->insert_or_assign("parameters_file", paramsPath);
    if (toml::table* p = fl->get_as<toml::table>("parameters")) {
      for (const char* g : kGainParameters) p->erase(g);
    }
    if (toml::table* s = sc.get_as<toml::table>("spacecraft")) {
      if (auto f = s->get("file") ? s->get("file")->value<std::string>() : std::nullopt; f && fs::path(*f).is_relative()) {
        s->insert_or_assign("file", (fs::absolute(o.scenario).parent_path() / *f).lexically_normal().string());
      }
    }
    std::ofstream out(tunedScenario);
    out << "# " << name << " with the gains of adcs-bench tune (" << paramsPath << ")\n\n" << sc << "\n";
  }

  {
    // Shortest round-trip values, as tune.json (nlohmann-json) prints them: the two files agree to the bit.
    std::ofstream csv(dir / "tune.csv");
    csv << "eval,kp_x_mult,kp_y_mult,kp_z_mult,kd_x_mult,kd_y_mult,kd_z_mult,kp_x,kp_y,kp_z,kd_x,kd_y,kd_z,ok,ape_sunlit_deg,"
           "ape_x_deg,ape_y_deg,ape_z_deg,objective,reason\n";
    for (const auto& e : evals) {
      csv << e.index;
      for (const double v : e.m) csv << fmt::format(",{}", v);
      for (const double v : e.gains) csv << fmt::format(",{}", v);
      csv << "," << (e.ok ? 1 : 0) << "," << (e.ape ? fmt::format("{}", *e.ape) : std::string());
      for (const double v : e.axis) csv << "," << (e.ok ? fmt::format("{}", v) : std::string());
      csv << fmt::format(",{},", e.f) << '"' << e.reason << "\"\n";
    }
  }
  {
    JsonWriter w;
    w.beginObject();
    w.value("scenario", fs::absolute(o.scenario).lexically_normal().string());
    w.value("duration_s", duration);
    w.value("metrics_start_s", metricsStart);
    w.value("kp_base", o.bases.kp);
    w.value("kd_base", o.bases.kd);
    w.value("limit_deg", o.limit_deg);
    w.value("penalty_weight", o.penaltyWeight);
    w.value("evaluations", static_cast<std::uint64_t>(evals.size()));
    w.value("optimizer_evaluations", static_cast<std::int64_t>(res.evaluations));
    w.value("iterations", static_cast<std::int64_t>(res.iterations));
    w.value("stop", res.stopReason);
    w.value("optimizer", tuneOptimizerName(o.optimizer));
    w.value("interrupted", interrupted);
    if (best != nullptr) {
      w.beginObject("best");
      w.value("eval", static_cast<std::int64_t>(best->index));
      w.beginObject("multipliers");
      for (std::size_t i = 0; i < 6; ++i) w.value(kGainParameters[i], best->m[i]);
      w.endObject();
      w.beginObject("parameters");
      for (std::size_t i = 0; i < 6; ++i) w.value(kGainParameters[i], best->gains[i]);
      w.endObject();
      w.value("ape_sunlit_deg", *best->ape);
      w.value("ape_x_deg", best->axis[0]);
      w.value("ape_y_deg", best->axis[1]);
      w.value("ape_z_deg", best->axis[2]);
      w.value("objective", best->f);
      w.value("constraint_met", best->axis[0] <= o.limit_deg && best->axis[1] <= o.limit_deg && best->axis[2] <= o.limit_deg);
      w.value("parameter_file", paramsPath);
      w.value("tuned_scenario", tunedScenario);
      w.value("run_dir", best->runDir);
      w.endObject();
    }
    w.beginArray("history");
    for (const auto& h : res.history) {
      w.beginObject();
      w.value("iteration", static_cast<std::int64_t>(h.iteration));
      w.value("evaluations", static_cast<std::int64_t>(h.evaluations));
      w.value("best_objective", h.bestF);
      w.value("step", h.step);
      w.endObject();
    }
    w.endArray();
    w.endObject();
    std::ofstream out(dir / "tune.json");
    out << w.str() << "\n";
  }

  if (best == nullptr) {
    std::fprintf(stderr, "adcs-bench tune: every evaluation failed (%zu); see %s\n", evals.size(), (dir / "tune.csv").c_str());
    for (const auto& e : evals) {
      if (!e.reason.empty()) {
        std::fprintf(stderr, "  eval %d: %s (%s/harness.log)\n", e.index, e.reason.c_str(), e.runDir.c_str());
        break;
      }
    }
    return interrupted ? 130 : 1;
  }
  if (!o.quiet) {
    std::fprintf(stdout, "tune %s: %zu simulations (%d optimizer evaluations, %d iterations, stop: %s)\n", name.c_str(), evals.size(),
                 res.evaluations, res.iterations, res.stopReason.c_str());
    std::fprintf(stdout, "best: evaluation %d, mean APE sunlit %.4f deg, per axis %.4f %.4f %.4f deg (limit %.1f: %s), objective %.4f\n",
                 best->index, *best->ape, best->axis[0], best->axis[1], best->axis[2], o.limit_deg,
                 (best->axis[0] <= o.limit_deg && best->axis[1] <= o.limit_deg && best->axis[2] <= o.limit_deg) ? "met" : "NOT met",
                 best->f);
    std::fprintf(stdout, "  Kp = %g diag(%.4f, %.4f, %.4f)  ->  control.kp = %.6g %.6g %.6g N m\n", o.bases.kp, best->m[0], best->m[1],
                 best->m[2], best->gains[0], best->gains[1], best->gains[2]);
    std::fprintf(stdout, "  Kd = %g diag(%.4f, %.4f, %.4f)  ->  control.kd = %.6g %.6g %.6g N m s\n", o.bases.kd, best->m[3], best->m[4],
                 best->m[5], best->gains[3], best->gains[4], best->gains[5]);
    std::fprintf(stdout, "tune: wrote %s (adcs-fsw --params), %s, %s, %s\n", paramsPath.c_str(), tunedScenario.c_str(),
                 (dir / "tune.json").c_str(), (dir / "tune.csv").c_str());
  }
  return interrupted ? 130 : 0;
}

}  // namespace adcs::bench::campaign
