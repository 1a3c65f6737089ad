#include "adcs/daemon/truth_csv.hpp"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

namespace adcs::daemon {

const std::string& truthCsvHeader() {
  static const std::string kHeader =
      "t_s,q_BI_w,q_BI_x,q_BI_y,q_BI_z,omega_BI_B_x,omega_BI_B_y,omega_BI_B_z,"
      "r_I_km_x,r_I_km_y,r_I_km_z,v_I_km_s_x,v_I_km_s_y,v_I_km_s_z,sun_fraction,"
      "dipole_B_x,dipole_B_y,dipole_B_z,"
      "torque_gg_B_x,torque_gg_B_y,torque_gg_B_z,torque_aero_B_x,torque_aero_B_y,torque_aero_B_z,"
      "torque_srp_B_x,torque_srp_B_y,torque_srp_B_z,torque_rmm_B_x,torque_rmm_B_y,torque_rmm_B_z,"
      "torque_mtq_B_x,torque_mtq_B_y,torque_mtq_B_z,coil_power_W";
  return kHeader;
}

TruthCsvWriter::~TruthCsvWriter() { close(); }

tl::expected<void, std::string> TruthCsvWriter::open(const std::string& path) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    return tl::make_unexpected(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
  }
  fmt::print(file_, "{}\n", truthCsvHeader());
  return {};
}

void TruthCsvWriter::write(const TruthRow& r) {
  if (file_ == nullptr) return;
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "{:.3f}", r.t_s);
  const auto put = [&out](double v) { fmt::format_to(out, ",{:.10g}", v); };
  for (double v : r.q_BI) put(v);
  for (double v : r.omega_BI_B_radps) put(v);
  for (double v : r.r_I_km) put(v);
  for (double v : r.v_I_kmps) put(v);
  put(r.sunFraction);
  for (double v : r.dipole_B_Am2) put(v);
  for (double v : r.torqueGravityGradient_B_Nm) put(v);
  for (double v : r.torqueAero_B_Nm) put(v);
  for (double v : r.torqueSrp_B_Nm) put(v);
  for (double v : r.torqueResidual_B_Nm) put(v);
  for (double v : r.torqueMagnetorquer_B_Nm) put(v);
  put(r.coilPower_W);
  b.push_back('\n');
  std::fwrite(b.data(), 1, b.size(), file_);
}

void TruthCsvWriter::flush() {
  if (file_ != nullptr) std::fflush(file_);
}

void TruthCsvWriter::close() {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace adcs::daemon
