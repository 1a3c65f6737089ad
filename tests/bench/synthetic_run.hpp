#pragma once
// A synthetic run directory with known pointing errors, written as the harness would: truth.csv (the
// daemon's columns), bus.log (candump -L, frames from the ICD codec) and optionally scenario.toml and a
// harness-style metrics.json. Circular equatorial orbit; q_true = exp(e_p(t)) * q_ref, q_est such that
// q_true * conj(q_est) = exp(e_k).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "adcs/bench/metrics.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"

namespace synth {
namespace b = adcs::bench;
namespace p = adcs::protocol;
constexpr double kDeg = std::numbers::pi / 180.0;

inline b::Quat expRotvec(const b::Vec3& e) {
  const double a = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (a < 1e-15) return {1, 0, 0, 0};
  const double s = std::sin(a / 2) / a;
  return {std::cos(a / 2), e[0] * s, e[1] * s, e[2] * s};
}

struct Spec {
  int duration_s = 3000;
  double eclipseStart_s = 1200.0;
  double eclipseEnd_s = 2400.0;
  // e_p(t) in deg per axis, e_k in deg per axis
  std::function<b::Vec3(double, bool)> perf = [](double, bool sunlit) { return b::Vec3{sunlit ? 2.0 : 6.0, -1.0, 0.0}; };
  b::Vec3 knowledge_deg{0.3, -0.2, 0.1};
  bool writeScenario = false;
  std::string scenarioText;
  bool writeHarnessMetrics = true;
  bool dropColumn = false;  // leave out coil_power_W (report error path)
};

inline bool sunlitAt(const Spec& s, double t) { return !(t >= s.eclipseStart_s && t < s.eclipseEnd_s); }

inline void write(const std::filesystem::path& dir, const Spec& s) {
  std::filesystem::create_directories(dir);
  constexpr double R = 6878.0;
  const double w = 2.0 * std::numbers::pi / 5670.0;
  std::ofstream truth(dir / "truth.csv");
  truth << "t_s,q_BI_w,q_BI_x,q_BI_y,q_BI_z,omega_BI_B_x,omega_BI_B_y,omega_BI_B_z,r_I_km_x,r_I_km_y,r_I_km_z,"
           "v_I_km_s_x,v_I_km_s_y,v_I_km_s_z,sun_fraction,dipole_B_x,dipole_B_y,dipole_B_z,"
           "torque_gg_B_x,torque_gg_B_y,torque_gg_B_z,torque_aero_B_x,torque_aero_B_y,torque_aero_B_z,"
           "torque_srp_B_x,torque_srp_B_y,torque_srp_B_z,torque_rmm_B_x,torque_rmm_B_y,torque_rmm_B_z,"
           "torque_mtq_B_x,torque_mtq_B_y,torque_mtq_B_z"
        << (s.dropColumn ? "" : ",coil_power_W") << "\n";
  std::ofstream bus(dir / "bus.log");
  std::uint8_t sync = 0;
  const std::int64_t epoch_ns = 1'700'000'000'000'000'000;
  for (int c = 0; c < s.duration_s * 10; ++c) {
    const double t = c * 0.1;
    const std::int64_t ts = epoch_ns + static_cast<std::int64_t>(c) * 100'000'000;
    sync = static_cast<std::uint8_t>(sync % p::kSyncCounterMax + 1);
    bus << p::formatCandumpLine(p::encode(p::Sync{sync}), ts, "vcan0") << "\n";
    if (c % 10 != 0) continue;
    const bool sunlit = sunlitAt(s, t);
    const b::Vec3 r{R * std::cos(w * t), R * std::sin(w * t), 0.0};
    const b::Vec3 v{-R * w * std::sin(w * t), R * w * std::cos(w * t), 0.0};
    const b::Vec3 e = s.perf(t, sunlit);
    const b::Quat q = b::quatMultiply(expRotvec({e[0] * kDeg, e[1] * kDeg, e[2] * kDeg}), b::referenceAttitude(b::OrbitFrame::Jnanam, r, v));
    const auto& k = s.knowledge_deg;
    const b::Quat qe = b::quatMultiply(b::quatConjugate(expRotvec({k[0] * kDeg, k[1] * kDeg, k[2] * kDeg})), q);
    truth << fmt::format("{:.1f},{:.12f},{:.12f},{:.12f},{:.12f},0.001,-0.0011,0.0007,{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{}",
                         t, q[0], q[1], q[2], q[3], r[0], r[1], r[2], v[0], v[1], v[2], sunlit ? 1.0 : 0.0);
    truth << fmt::format(",{:.4f},0.01,-0.02", 0.1 * std::sin(t / 100.0));
    for (int i = 0; i < 15; ++i) truth << fmt::format(",{:.3e}", 1e-7 * std::sin(t / 300.0 + i));
    if (!s.dropColumn) truth << fmt::format(",{:.4f}", 0.2 + 0.1 * std::sin(t / 100.0));
    truth << "\n";
    p::AdcsAttitudeEstimate att;
    att.q_BI = qe;
    p::AdcsRateEstimate rate;
    rate.omega_BI_B_radps = {0.001, -0.0011, 0.0007};
    rate.mode = t < 100.0 ? p::AdcsMode::Detumbling : p::AdcsMode::Nominal;
    rate.eclipse = !sunlit;
    rate.estimateValid = true;
    rate.controlActive = true;
    rate.syncCounter = sync;
    p::MtqCommand cmd;
    cmd.duty = {0.5 * std::sin(t / 100.0), 0.1, -0.2};
    cmd.enabled = {true, true, true};
    cmd.syncCounter = sync;
    bus << p::formatCandumpLine(p::encode(att), ts + 2'000'000, "vcan0") << "\n";
    bus << p::formatCandumpLine(p::encode(rate), ts + 2'100'000, "vcan0") << "\n";
    bus << p::formatCandumpLine(p::encode(cmd), ts + 2'200'000, "vcan0") << "\n";
  }
  if (s.writeScenario) std::ofstream(dir / "scenario.toml") << s.scenarioText;
  if (s.writeHarnessMetrics) {
    std::ofstream(dir / "metrics.json") << "{\n  \"scenario\": \"synthetic\",\n  \"sim_duration_s\": 3000,\n"
                                           "  \"pointing\": {\"sunlit\": {\"ape_mean_deg\": 1.0}}\n}\n";
  }
}

}  // namespace synth
