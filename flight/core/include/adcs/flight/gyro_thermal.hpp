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
  // A sample is offered only once the MEKF has run this long since its initialisation or reset: right
  // after one the bias can be off by mrad/s, and one such sample bent k_z by 20 % in jnanam-nominal
  // (docs/flight.md "Gyro thermal drift"). Not a covariance gate: the drift noise below raises the bias
  // covariance, and a gate on it locked the learning out.
  double offerSettleTime_s{0.0};
  // Uncertainty of the applied coefficient, for the MEKF's bias process noise: the RLS sigma
  // (residual rms x sqrt(P_kk)), never below this floor, and the floor while k is not yet used (the
  // clamp there, 1e-3 rad/s/K, made the bias noise so large that the magnetometer alone lost the
  // attitude in every eclipse).
  double coeffSigmaFloor_radpsPerK{3.0e-5};
  // The unknown part of the drift, dk x dT/dt, is a slowly changing bias rate; it enters the MEKF as
  // rate random walk with this correlation time: sigma_u^2 += sigma_k^2 (dT/dt)^2 tau.
  double driftCorrelationTime_s{0.0};
  double rateTimeConstant_s{60.0};  // first-order filter on dT/dt (the register's 0.002 K LSB steps)
  // The coefficient as three MEKF states instead of this regression (mekf.hpp "Thermal states"): the
  // filter carries k's covariance and its correlation with the bias, so the first eclipse, before any
  // temperature swing has been seen, is flown with k unknown to the data sheet's spread instead of
  // k = 0 taken as exact (docs/flight.md "Gyro thermal coefficient in the filter").
  bool filterStates{true};
  // Prior 1-sigma of k per axis: the BMX160's +-0.05 deg/s/K ("Zero-Rate Offset change over
  // Temperature") read as a uniform spread, 8.73e-4 / sqrt(3).
  double coeffInitSigma_radpsPerK{5.04e-4};
  // Random walk of k [rad/s/K/sqrt(s)]: lets the filter follow a coefficient that is not constant over
  // the temperature range (0.5 % of the prior per orbit). 3e-7 (5 %, session 7) kept k's sigma at
  // ~1e-5 rad/s/K, 2e-4 rad/s of bias over an eclipse's 20 K, and 4 of 10 jnanam-commissioning runs
  // above 5 deg of knowledge error where b lies along nadir (docs/results.md "Issue 14, session 8").
  double coeffRandomWalk_radpsPerKPerRtS{3.0e-8};
};

class GyroThermalModel {
 public:
  void reset() noexcept { *this = GyroThermalModel{}; }
  /// Offer a sample: the MEKF bias [rad/s] at board temperature T [K], taken at time t [s], when the
  /// estimate is well observed (sun and magnetometer in the filter). Returns true if it was used.
  bool offer(double t_s, double T_K, const Vec3& bias_B_radps, const GyroThermalParameters& p) noexcept;
  /// The coefficient to apply (zero until the samples span minSpan_K) [rad/s/K].
  Vec3 coefficient(const GyroThermalParameters& p) const noexcept;
  /// 1-sigma of the applied coefficient per axis [rad/s/K]: the floor until it is used, then the RLS
  /// sigma with the floor.
  Vec3 coefficientSigma(const GyroThermalParameters& p) const noexcept;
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
  Vec3 residualVar_{Vec3::Zero()};  // exponentially weighted a-priori residual variance per axis [(rad/s)^2]
};

}  // namespace adcs::flight
