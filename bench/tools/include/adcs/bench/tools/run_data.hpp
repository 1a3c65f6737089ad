#pragma once
// A run directory read back as a black box for the analysis tools: truth.csv by column name (any extra
// columns are kept for the report), the flight software's telemetry decoded from bus.log (one row per
// control cycle: estimated q_BI, rate, gyro bias, mode, eclipse flag, attitude error, magnetorquer duty),
// and the few scenario keys the metrics need ([run] metrics window, [flight] orbit_frame).
//
// Times: truth rows carry the plant's sim time t_s; a bus frame's time is its cycle's bus time (SYNCs
// before it x the ICD control period), as adcs/bench/run_files.hpp does, so nothing depends on the
// wall-clock timestamps of the log.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/bench/metrics.hpp"
#include "adcs/bench/tools/error_metric.hpp"

namespace adcs::bench::tools {

struct CsvTable {
  std::vector<std::string> columns;
  std::map<std::string, std::size_t, std::less<>> index;
  std::vector<std::vector<double>> rows;
  // The column `name`, or an error naming the file and the column.
  tl::expected<std::vector<double>, std::string> column(const std::string& name) const;
  std::string path;
};
tl::expected<CsvTable, std::string> readCsv(const std::string& path);

struct TelemetryRow {
  double t_s = 0.0;
  std::uint8_t syncCounter = 0;
  bool haveAttitude = false;
  std::array<double, 4> q_BI_est{1, 0, 0, 0};
  bool haveRate = false;
  std::array<double, 3> omega_BI_B_est{};
  int mode = -1;
  bool eclipse = false;
  bool estimateValid = false;
  bool controlActive = false;
  bool haveBias = false;
  std::array<double, 3> gyroBias_B_radps{};
  bool haveAttitudeError = false;
  std::array<double, 3> attitudeError_B_rad{};
  bool haveDuty = false;
  std::array<double, 3> duty{};
  // 0x3D0 (1 Hz, the TIME cycles only): the residual dipole eq. 86 compensates and its status.
  bool haveResidualDipole = false;
  std::array<double, 3> residualDipole_B_Am2{};
  double residualDipoleSigma_Am2 = 0.0;  // the largest per-axis 1-sigma; 0.0063 = ">= 0.0063 or none"
  bool residualEstimationEnabled = false;
  bool residualEstimateActive = false;
};

struct BusTelemetry {
  std::vector<TelemetryRow> cycles;  // cycles in which the ADCS said anything
  std::uint64_t frames = 0;
  std::uint64_t syncs = 0;
  std::uint64_t decodeErrors = 0;
};
tl::expected<BusTelemetry, std::string> readBusTelemetry(const std::string& path);

struct ScenarioKeys {
  OrbitFrame frame = OrbitFrame::Jnanam;
  double metricsStart_s = 0.0;
  std::optional<double> metricsEnd_s;
  bool metricsFromNominal = false;
};
// Missing file: the defaults (JNANAM frame, the whole run). A file that does not parse is an error.
tl::expected<ScenarioKeys, std::string> readScenarioKeys(const std::string& path);

struct ErrorSeries {
  std::vector<ErrorSample> performance;  // every truth sample
  std::vector<ErrorSample> knowledge;    // truth samples with a valid estimate of the same cycle
  std::optional<double> nominalEntry_s;  // first Nominal the ADCS reported
};

// e_p = rotvec(q_true * conj(q_ref(r, v))), e_k = rotvec(q_true * conj(q_est)); sunlit = sun_fraction >= 0.5
// (the harness's split). An estimate counts for a truth sample when it is the latest one at or before
// it and at most maxEstimateAge_s older.
tl::expected<ErrorSeries, std::string> errorSeries(const CsvTable& truth, const BusTelemetry& bus, OrbitFrame frame,
                                                   double maxEstimateAge_s = 0.15);

}  // namespace adcs::bench::tools
