#pragma once
// Magnetorquer model (JNANAM "Actuator model", eq. 87-90; Pegasus eq. 2.27, 2.30, table 4.6).
// A coil is driven by an H-bridge at constant supply voltage V with a signed PWM duty d. Within each PWM
// on-interval the current rises as I(t) = V/R (1 - exp(-t/tau)), tau = L/R, and the bridge quenches it at
// the end of the interval (fast decay), so the period-average current is
//   I_avg = sign(d) V/R [ |d| - (tau/T)(1 - exp(-|d| T / tau)) ]            (= d V/R for L = 0)
// the dipole is m = mu_t N I_avg A (eq. 87; mu_t = 0.3 (l/d)^1.5 for rods, 1 for air/PCB coils), clipped
// at m_max, and the supply power is P = V |I_avg| (eq. 89-90 averaged over the period).
#include <cstdint>

#include <Eigen/Core>

#include "adcs/plant/config.hpp"

namespace adcs::plant {

// mu_t of eq. 87.
[[nodiscard]] double coilCoreGain(const CoilConfig& coil);
// Dipole per ampere: mu_t N A [A m^2 / A].
[[nodiscard]] double coilDipolePerAmp(const CoilConfig& coil);

struct CoilOutput {
  double current_A = 0.0;    // signed period-average current
  double peakCurrent_A = 0.0;
  double dipole_Am2 = 0.0;   // signed, along the coil's axis (polarity applied)
  double power_W = 0.0;
  bool saturated = false;    // dipole clipped at m_max
  bool overRated = false;    // peak current above the rated current
};

// duty in [-1, 1] (clipped by the caller); pwmPeriod_s = 1 / f_PWM.
[[nodiscard]] CoilOutput coilOutput(const CoilConfig& coil, double duty, double pwmPeriod_s);

}  // namespace adcs::plant
