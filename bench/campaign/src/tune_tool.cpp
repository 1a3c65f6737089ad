// adcs-bench tune: the command line of runTune (tune.hpp).
#include <memory>
#include <sstream>
#include <thread>

#include "adcs/bench/campaign/subcommands.hpp"
#include "adcs/bench/campaign/tune.hpp"

namespace adcs::bench::campaign {
namespace {
// "a,b,c,d,e,f" or one number for all six.
bool parseSix(const std::string& text, Multipliers& out) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) return false;
    } catch (...) {
      return false;
    }
  }
  if (v.size() == 1) v.assign(6, v[0]);
  if (v.size() != 6) return false;
  for (std::size_t i = 0; i < 6; ++i) out[i] = v[i];
  return true;
}
}  // namespace

std::function<int()> addTuneCommand(CLI::App& app, CLI::App*& sub) {
  auto o = std::make_shared<TuneOptions>();
  struct Text {
    std::string lower, upper, x0, keep = "none";
    double duration = 0.0, metricsStart = -1.0;
  };
  auto t = std::make_shared<Text>();
  o->pool.jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  sub = app.add_subcommand("tune", "PD gain tuning (JNANAM \"Gain Tuning\"): NLopt (Nelder-Mead by default) over the Kp/Kd multipliers, writes an adcs-fsw parameter file");
  sub->footer(
      "Minimises the mean sunlit APE of a run over the six multipliers of Kp = kp_base diag(Kp_x, Kp_y, Kp_z),\n"
      "Kd = kd_base diag(Kd_x, Kd_y, Kd_z), each in [1, 500], with every per-axis mean APE <= 20 deg (penalty), by\n"
      "NLopt (one simulation at a time; --optimizer builtin-nm runs the 4 trial points of a simplex step in parallel);\n"
      "--executor slurm submits every batch as a Slurm job array; writes DIR/tuned-gains.toml (adcs-fsw --params),\n"
      "DIR/tuned-scenario.toml, DIR/tune.json and DIR/tune.csv.\n\n"
      "Examples:\n"
      "  adcs-bench tune config/scenarios/jnanam-nominal.toml --jobs 2 --max-evals 80\n"
      "  adcs-bench tune config/scenarios/jnanam-nominal.toml --duration 3000 --metrics-start 1000 --max-evals 30\n"
      "  adcs-bench tune config/scenarios/jnanam-nominal.toml --kp-base 3e-10 --kd-base 3e-8 --x0 17,161,139,152,117,142\n"
      "  adcs-fsw --params runs/t1/tuned-gains.toml ...   |   adcs-bench run runs/t1/tuned-scenario.toml\n"
      "See docs/bench.md \"tune\".");
  sub->add_option("scenario", o->scenario, "scenario to tune on (e.g. config/scenarios/jnanam-nominal.toml)")->required();
  sub->add_option("--jobs,-j", o->pool.jobs, "simulations in parallel")->capture_default_str();
  sub->add_option("--max-evals", o->maxEvaluations, "budget of objective evaluations (simulations asked by the optimiser)")->capture_default_str();
  sub->add_option("--max-iter", o->maxIterations, "builtin-nm: Nelder-Mead iterations")->capture_default_str();
  sub->add_option("--duration", t->duration, "shorten each run to this sim time [s]");
  sub->add_option("--metrics-start", t->metricsStart, "start of the APE window [s] (default: the scenario's metrics_start_s)");
  sub->add_option("--kp-base", o->bases.kp, "Kp_base [N m] (the document's 1e-5)")->capture_default_str();
  sub->add_option("--kd-base", o->bases.kd, "Kd_base [N m s] (the document's 1e-4)")->capture_default_str();
  sub->add_option("--lower", t->lower, "lower bounds of the 6 multipliers Kp_x,Kp_y,Kp_z,Kd_x,Kd_y,Kd_z (or one number; default 1)");
  sub->add_option("--upper", t->upper, "upper bounds (default 500)");
  sub->add_option("--x0", t->x0, "initial multipliers (default the document's midpoint (lower + upper) / 2)");
  sub->add_option("--step", o->initialStepFraction, "initial simplex step, fraction of each log range")->capture_default_str();
  sub->add_option("--limit", o->limit_deg, "per-axis mean APE limit [deg]")->capture_default_str();
  sub->add_option("--penalty", o->penaltyWeight, "penalty per deg above the limit")->capture_default_str();
  sub->add_option("--write", o->paramsOut, "parameter file to write (default DIR/tuned-gains.toml)");
  sub->add_option("--out", o->outDir, "tuning directory (default runs/tune-<scenario>-<UTC time>)");
  sub->add_option("--keep", t->keep, "keep truth.csv and bus.log of: all, failed or none (default) of the runs")->capture_default_str();
  sub->add_flag("--sequential", [o](std::int64_t) { o->speculative = false; },
                "builtin-nm: one point at a time (default: the 4 trial points of a step in parallel; NLopt is always sequential)");
  sub->add_option("--clock", o->pool.clock, "pacing of the runs")->capture_default_str();
  sub->add_option("--plantd", o->pool.plantdPath, "adcs-plantd executable (default: next to adcs-bench)");
  sub->add_option("--fsw", o->pool.fswPath, "adcs-fsw executable (default: next to adcs-bench)");
  sub->add_option("--bench", o->pool.benchExe, "adcs-bench executable for the runs (default: this one)");
  sub->add_flag("--quiet", o->quiet, "no progress and no summary");
  auto executor = std::make_shared<std::string>("local");
  addExecutorOptions(*sub, *executor, o->executor.slurm, false);
  auto optimizer = std::make_shared<std::string>(tuneOptimizerName(o->optimizer));
  sub->add_option("--optimizer", *optimizer,
                  "neldermead (NLopt, the default), sbplx (NLopt Subplex), bobyqa (NLopt BOBYQA) or builtin-nm (the former "
                  "hand-written Nelder-Mead, for comparison; docs/bench.md \"tune\")")
      ->capture_default_str();
  return [o, t, executor, optimizer]() {
    if (!parseTuneOptimizer(*optimizer, o->optimizer)) {
      std::fprintf(stderr, "adcs-bench tune: --optimizer %s: expected sbplx, bobyqa, neldermead or builtin-nm\n", optimizer->c_str());
      return 2;
    }
    if (!parseExecutorKind(*executor, o->executor.kind)) {
      std::fprintf(stderr, "adcs-bench tune: --executor %s: expected local or slurm\n", executor->c_str());
      return 2;
    }
    if (!t->lower.empty() && !parseSix(t->lower, o->lower)) {
      std::fprintf(stderr, "adcs-bench tune: --lower: expected 6 comma-separated numbers or one\n");
      return 2;
    }
    if (!t->upper.empty() && !parseSix(t->upper, o->upper)) {
      std::fprintf(stderr, "adcs-bench tune: --upper: expected 6 comma-separated numbers or one\n");
      return 2;
    }
    if (!t->x0.empty()) {
      Multipliers x{};
      if (!parseSix(t->x0, x)) {
        std::fprintf(stderr, "adcs-bench tune: --x0: expected 6 comma-separated numbers or one\n");
        return 2;
      }
      o->x0 = x;
    }
    if (t->duration != 0.0) {
      if (!(t->duration > 0.0)) {
        std::fprintf(stderr, "adcs-bench tune: --duration must be > 0\n");
        return 2;
      }
      o->duration_s = t->duration;
    }
    if (t->metricsStart >= 0.0) o->metricsStart_s = t->metricsStart;
    if (t->keep == "all") {
      o->keep = KeepFiles::All;
    } else if (t->keep == "failed") {
      o->keep = KeepFiles::Failed;
    } else if (t->keep == "none") {
      o->keep = KeepFiles::None;
    } else {
      std::fprintf(stderr, "adcs-bench tune: --keep %s: expected all, failed or none\n", t->keep.c_str());
      return 2;
    }
    if (o->pool.jobs < 1 || o->maxEvaluations < 7) {
      std::fprintf(stderr, "adcs-bench tune: need --jobs >= 1 and --max-evals >= 7 (the initial simplex)\n");
      return 2;
    }
    return runTune(*o);
  };
}

}  // namespace adcs::bench::campaign
