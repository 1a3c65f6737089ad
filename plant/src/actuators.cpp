#include "adcs/plant/actuators.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::plant {

double coilCoreGain(const CoilConfig& coil) {
  if (coil.kind == CoilKind::Rod) return 0.3 * std::pow(coil.rodLength_m / coil.rodDiameter_m, 1.5);  // eq. 87
  return 1.0;
}

double coilDipolePerAmp(const CoilConfig& coil) {
  return coilCoreGain(coil) * static_cast<double>(coil.turns) * coil.area_m2;
}

CoilOutput coilOutput(const CoilConfig& coil, double duty, double pwmPeriod_s) {
  CoilOutput out;
  const double d = std::clamp(duty, -1.0, 1.0);
  const double a = std::abs(d);
  if (a == 0.0) return out;
  const double iOn = coil.supplyVoltage_V / coil.resistance_Ohm;  // eq. 89, steady on-current
  double avgFraction = a;
  double peakFraction = 1.0;
  if (coil.inductance_H > 0.0) {
    const double tau = coil.inductance_H / coil.resistance_Ohm;
    const double x = a * pwmPeriod_s / tau;
    avgFraction = a - (tau / pwmPeriod_s) * (-std::expm1(-x));
    peakFraction = -std::expm1(-x);
  }
  const double sign = d > 0.0 ? 1.0 : -1.0;
  out.current_A = sign * iOn * avgFraction;
  out.peakCurrent_A = iOn * peakFraction;
  out.power_W = coil.supplyVoltage_V * std::abs(out.current_A);  // eq. 90, period average
  double m = coilDipolePerAmp(coil) * out.current_A;              // eq. 87
  if (coil.maxDipole_Am2 > 0.0 && std::abs(m) > coil.maxDipole_Am2) {
    m = std::copysign(coil.maxDipole_Am2, m);
    out.saturated = true;
  }
  out.dipole_Am2 = coil.polarity * m;
  out.overRated = coil.ratedCurrent_A > 0.0 && out.peakCurrent_A > coil.ratedCurrent_A;
  return out;
}

}  // namespace adcs::plant
