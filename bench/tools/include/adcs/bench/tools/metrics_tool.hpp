#pragma once
// `adcs-bench metrics RUN_DIR`: the JNANAM "Error Metric" section over a run directory. Reads truth.csv,
// bus.log and scenario.toml (optional), writes RUN_DIR/metrics/{ape,ake,mpe,mke,rpe,rke,dpe}.csv and
// RUN_DIR/metrics/telemetry.csv (the ADCS's telemetry per cycle, for the report), and merges the member
// "error_metric" into RUN_DIR/metrics.json (every other member of the harness is kept).
#include <cstdint>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "adcs/bench/metrics.hpp"

namespace adcs::bench::tools {

struct MetricsToolOptions {
  std::optional<OrbitFrame> frame;      // default: the scenario's [flight] orbit_frame
  std::optional<double> start_s;        // evaluation window; default: the scenario's, else the whole run
  std::optional<double> end_s;
  double meanWindow_s = 500.0;          // JNANAM eqs. (13)-(16)
  double driftWindow_s = 250.0;         // JNANAM eq. (17), SSO
  std::size_t resamples = 1000;
  std::uint64_t seed = 1;
  double block_s = 100.0;               // moving-block length of the instantaneous series
  double confidence = 0.95;
  double maxEstimateAge_s = 0.15;
  bool writeFiles = true;
};

struct MetricsToolResult {
  std::string json;   // the "error_metric" member's value
  std::string table;  // human-readable summary
  double start_s = 0.0;
  double end_s = 0.0;
};

tl::expected<MetricsToolResult, std::string> runErrorMetric(const std::string& runDir, const MetricsToolOptions& o);

}  // namespace adcs::bench::tools
