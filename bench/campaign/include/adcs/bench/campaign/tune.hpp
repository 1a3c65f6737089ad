#pragma once
// `adcs-bench tune SCENARIO.toml` (issue 7): the JNANAM design document's "Gain Tuning" procedure made
// practical. The document minimises the overall mean APE over the six PD gain multipliers
//   Kp = Kp_base diag(Kp_x, Kp_y, Kp_z), Kd = Kd_base diag(Kd_x, Kd_y, Kd_z), Kp_base 1e-5, Kd_base 1e-4,
// bounds 1..500 ("Based on original code: 1 to 500 for each axis"), subject to every per-axis mean APE
// <= 20 deg, with fmincon (interior point). Here: Nelder-Mead (nelder_mead.hpp) in log(multiplier)
// coordinates with projection onto the bounds, the constraint as an exterior penalty, a simulation
// failure scored 1e6 as the document's objective_function does, and the candidates of one simplex step
// run in parallel as `adcs-bench run` children (run_pool.hpp). The flight parameters are
// control.kp.{x,y,z} [N m] and control.kd.{x,y,z} [N m s] (docs/flight.md "PD gains").
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "adcs/bench/campaign/campaign.hpp"
#include "adcs/bench/campaign/nlopt_minimiser.hpp"

namespace adcs::bench::campaign {

inline constexpr std::array<const char*, 6> kGainParameters{"control.kp.x", "control.kp.y", "control.kp.z",
                                                            "control.kd.x", "control.kd.y", "control.kd.z"};
using Multipliers = std::array<double, 6>;  // Kp_x Kp_y Kp_z Kd_x Kd_y Kd_z (the document's order)

struct GainBases {
  double kp = 1e-5;  // Kp_base of the document's listing [N m]
  double kd = 1e-4;  // Kd_base [N m s]
};
// The six flight parameter values of the multipliers, in kGainParameters order.
std::array<double, 6> gainValues(const Multipliers& m, const GainBases& b);

// The document's constraint as a penalty: mean APE + weight x sum_i max(0, axis_i - limit).
double penalisedObjective(double apeMean_deg, const std::array<double, 3>& axisMean_deg, double limit_deg, double weight);
inline constexpr double kFailedEvaluation = 1e6;  // the document's "Large value for failed simulations"

struct TuneOptions {
  std::string scenario;
  std::string outDir;                      // default runs/tune-<name>-<UTC time>
  std::optional<double> duration_s;
  std::optional<double> metricsStart_s;
  GainBases bases;
  Multipliers lower{1, 1, 1, 1, 1, 1};
  Multipliers upper{500, 500, 500, 500, 500, 500};
  std::optional<Multipliers> x0;           // default (lower + upper) / 2, the document's initial guess
  double initialStepFraction = 0.25;       // of the log range per coordinate
  double limit_deg = 20.0;
  double penaltyWeight = 10.0;
  int maxEvaluations = 60;
  int maxIterations = 30;
  double fTolerance_deg = 0.01;
  double xTolerance = 0.01;                // in log(multiplier): 1 %
  bool speculative = true;                 // builtin-nm only: the 4 trial points of a step as one batch
  TuneOptimizer optimizer = TuneOptimizer::NloptNelderMead;  // chosen by measurement: docs/bench.md "tune"
  std::string paramsOut;                   // default DIR/tuned-gains.toml
  KeepFiles keep = KeepFiles::None;
  bool quiet = false;
  PoolOptions pool;
  ExecutorOptions executor;                // local pool or one Slurm job array per batch of candidates
};

// Exit status: 0 a best candidate was found and written, 1 every evaluation failed, 2 bad input, 130 interrupted.
int runTune(const TuneOptions& options);

// The parameter file adcs-fsw loads (--params, or [flight] parameters_file): the base parameter file's
// tables (when given) with control.kp / control.kd replaced by `gains`.
tl::expected<void, std::string> writeGainParameterFile(const std::string& path, const std::string& baseParametersFile,
                                                       const std::array<double, 6>& gains, const std::string& header);

}  // namespace adcs::bench::campaign
