#pragma once
// Rate filter for the magnetic LQR (issue 14; docs/flight.md "LQR rate filter").
//
// Why: the LQR's rate gain turns gyro noise into dipole noise. With the Pegasus gyro (0.0181 deg/s/
// sqrt(Hz), 7e-4 rad/s per 10 Hz sample) that saturated the PCB coils (0.11 A m^2 in the window) half
// the time in steady pointing, flipping sign every cycle: a random torque of ~3e-6 N m that walked the
// roll axis (x along track, no gravity-gradient stiffness with J_y = J_z) to 10-15 deg once per orbit.
//
// A first-order complementary filter on omega_BT with the commanded torque as feed-forward:
//   predict  w- = w + dt J^-1 ((m_cmd + m_res) x b)      (the dipole in the coils since the last cycle)
//   correct  w  = w- + a (w_meas - w-),  a = dt / (tau + dt)
// The feed-forward keeps the LQR's own torque free of the filter's lag; only unmodelled torques
// (~1e-7 N m: tau x 1e-7 / J ~ 1e-4 rad/s at most at tau = 2 s) lag. Gyroscopic, gravity-gradient and
// target-frame terms (< 1e-8 N m equivalent) are left to the correction. Fixed size, no allocation.
#include "adcs/flight/attitude.hpp"

namespace adcs::flight {

class LqrRateFilter {
 public:
  void reset() noexcept { valid_ = false; }
  bool valid() const noexcept { return valid_; }

  /// One cycle. omegaMeas_BT: the rate relative to the target from the gyro (bias removed) [rad/s];
  /// measured: whether that rate is from this cycle's gyro sample; torqueFf_B: the torque of the dipole
  /// in the coils since the last cycle, (m_cmd + m_res) x b [N m]; J: inertia diagonal [kg m^2];
  /// tau_s: time constant (<= 0: no filtering, the measurement). Returns the rate for the LQR.
  const Vec3& update(const Vec3& omegaMeas_BT_B_radps, bool measured, const Vec3& torqueFf_B_Nm, const Vec3& J_kgm2,
                     double dt_s, double tau_s) noexcept;

 private:
  bool valid_{false};
  Vec3 omega_BT_B_radps_{Vec3::Zero()};
};

}  // namespace adcs::flight
