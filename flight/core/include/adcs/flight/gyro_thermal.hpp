#pragma once
// Online temperature coefficient of the gyro zero-rate offset.
//
// Why: the BMX160's zero-rate offset moves by up to +-0.05 deg/s/K ("Zero-Rate Offset change over
// Temperature", gyroscope table) and the board swings by ~35 K between sunlight and eclipse, so the bias
// walks by up to 0.03 rad/s each orbit. The MEKF follows that in sunlight (sun + magnetometer), but in
// eclipse the magnetometer alone cannot: the knowledge error grew to tens of degrees (docs/flight.md
// "Eclipse knowledge"). The per-unit coefficient is unknown (sensor.gyroTempCoeff holds a ground
// calibration when there is one), so it is learned in flight: while the sun is in the filter, the
// MEKF's bias estimates are regressed on the board temperature (recursive least squares per axis,
// bias = c + k (T - T_ref), exponential forgetting); once the samples span enough temperature, every
// cycle's temperature change moves the MEKF bias by k dT, in eclipse as in sunlight.
#include "adcs/flight/attitude.hpp"

namespace adcs::flight {

struct GyroThermalParameters {
  bool enabled{true};
  double samplePeriod_s{10.0};     // one regression sample per 10 s (successive MEKF biases are correlated)
  double forgetTime_s{20000.0};    // exponential forgetting, ~3.5 JNANAM orbits
  double minSpan_K{4.0};           // temperature span the samples must cover before k is used
  double maxCoeff_radpsPerK{1.0e-3};  // clamp: the data sheet's 0.05 deg/s/K is 8.7e-4 rad/s/K
  int minSamples{10};              // and at least this many samples (100 s at the 10 s period) before k is used
};

class GyroThermalModel {
 public:
  void reset() noexcept { *this = GyroThermalModel{}; }
  /// Offer a sample: the MEKF bias [rad/s] at board temperature T [K], taken at time t [s], when the
  /// estimate is well observed (sun and magnetometer in the filter). Returns true if it was used.
  bool offer(double t_s, double T_K, const Vec3& bias_B_radps, const GyroThermalParameters& p) noexcept;
  /// The coefficient to apply (zero until the samples span minSpan_K) [rad/s/K].
  Vec3 coefficient(const GyroThermalParameters& p) const noexcept;
  int samples() const noexcept { return n_; }
  double span_K() const noexcept { return n_ > 0 ? tMax_K_ - tMin_K_ : 0.0; }

 private:
  bool started_{false};
  double tRef_K_{0.0};
  double lastSample_s_{0.0};
  double tMin_K_{0.0}, tMax_K_{0.0};
  int n_{0};
  // Per axis: parameters [c, k] and their 2x2 information inverse (RLS covariance).
  Eigen::Matrix<double, 2, 3> theta_{Eigen::Matrix<double, 2, 3>::Zero()};
  Eigen::Matrix2d P_{Eigen::Matrix2d::Identity() * 1e6};
};

}  // namespace adcs::flight
