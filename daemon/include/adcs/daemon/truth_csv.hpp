#pragma once
// truth.csv: the plant's truth at a fixed rate (issue 6). Inertial frame TEME; lengths in km for r and v
// as the column names say, everything else SI. One header line, then one line per sample; the file is
// flushed on close() and by flush() (the daemon calls it on SIGINT/SIGTERM).
#include <array>
#include <cstdio>
#include <string>

#include <tl/expected.hpp>

namespace adcs::daemon {

struct TruthRow {
  double t_s = 0.0;
  std::array<double, 4> q_BI{1.0, 0.0, 0.0, 0.0};  // w, x, y, z (Hamilton, x_B = q_BI * x_I)
  std::array<double, 3> omega_BI_B_radps{};              // rad/s
  std::array<double, 3> r_I_km{};                  // TEME
  std::array<double, 3> v_I_kmps{};                // TEME
  double sunFraction = 1.0;                        // 0 umbra .. 1 full sun
  std::array<double, 3> dipole_B_Am2{};                // A m^2, applied magnetorquer dipole
  std::array<double, 3> torqueGravityGradient_B_Nm{}; // N m
  std::array<double, 3> torqueAero_B_Nm{};            // N m
  std::array<double, 3> torqueSrp_B_Nm{};             // N m
  std::array<double, 3> torqueResidual_B_Nm{};        // N m (residual magnetic dipole)
  std::array<double, 3> torqueMagnetorquer_B_Nm{};    // N m
  double coilPower_W = 0.0;
};

// The header, in column order (also used by the bench to read the file back).
const std::string& truthCsvHeader();

class TruthCsvWriter {
 public:
  TruthCsvWriter() = default;
  TruthCsvWriter(const TruthCsvWriter&) = delete;
  TruthCsvWriter& operator=(const TruthCsvWriter&) = delete;
  ~TruthCsvWriter();

  tl::expected<void, std::string> open(const std::string& path);
  void write(const TruthRow& row);
  void flush();
  void close();
  bool isOpen() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace adcs::daemon
