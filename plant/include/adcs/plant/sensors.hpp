#pragma once
// Sensor models: what the BMX160 (magnetometer, gyroscope, temperature), the six-panel photodiodes,
// the GNSS receiver and the EPS would report. Truth goes in (body frame = sensor frame: JNANAM "Positions
// and Orientation" aligns the BMX160 axes with the body axes), bus-ready readings come out.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "adcs/plant/config.hpp"
#include "adcs/plant/plant.hpp"
#include "adcs/plant/rng.hpp"

namespace adcs::plant {

// What the active scenario faults do to one sample of one sensor (assembled by the plant).
struct FaultEffect {
  bool off = false;         // no valid reading
  bool stuck = false;       // repeat the previous reading
  bool dropout = false;     // intermittent: this sample is missing
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d spike = Eigen::Vector3d::Zero();
  double noiseScale = 1.0;
};

// Round to the nearest LSB and clip to the int16 register (or to +-limit LSB); reports saturation.
[[nodiscard]] std::int16_t quantise(double value, double lsb, double limitLsb, bool& saturated);

// JNANAM eq. 71, b_hat = (I + A) b + eta, extended with the zero-B offset, the sensitivity drift over
// temperature (BMX160 table) and the field of the energised magnetorquers at the sensor (C m).
class MagnetometerModel {
 public:
  MagnetometerModel(const MagnetometerConfig& config, std::uint64_t seed, bool randomErrors);
  [[nodiscard]] MagnetometerReading sample(const Eigen::Vector3d& field_B_T, const Eigen::Vector3d& mtqDipole_B_Am2,
                                           double temperature_K, const FaultEffect& fault);
  [[nodiscard]] const Eigen::Matrix3d& errorMatrix() const { return iPlusA_; }
  [[nodiscard]] const Eigen::Vector3d& zeroOffset() const { return offset_; }

 private:
  MagnetometerConfig cfg_;
  bool random_;
  Eigen::Matrix3d iPlusA_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tempDrift_ = Eigen::Vector3d::Zero();
  Rng rng_;
};

// JNANAM eq. 72-75 (Markley-Crassidis discretisation): w_k+1 = (I+A) w_true + (b_k+1 + b_k)/2
//   + sqrt(sv^2/dt + su^2 dt/12) N_v,  b_k+1 = b_k + su sqrt(dt) N_u; plus the zero-rate offset, its drift
// with temperature, the sensitivity drift, then the range's LSB and int16 saturation.
class GyroscopeModel {
 public:
  GyroscopeModel(const GyroscopeConfig& config, std::uint64_t seed, bool randomErrors);
  [[nodiscard]] GyroscopeReading sample(const Eigen::Vector3d& omega_B_radps, double temperature_K, double dt_s,
                                        const FaultEffect& fault);
  void setRange(GyroRange range) { range_ = range; }
  [[nodiscard]] GyroRange range() const { return range_; }
  [[nodiscard]] const Eigen::Vector3d& bias() const { return beta_; }
  [[nodiscard]] const Eigen::Matrix3d& errorMatrix() const { return iPlusA_; }
  [[nodiscard]] const Eigen::Vector3d& zeroRateOffset() const { return offset_; }

 private:
  GyroscopeConfig cfg_;
  bool random_;
  GyroRange range_;
  Eigen::Matrix3d iPlusA_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d offsetDrift_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sensDrift_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d beta_ = Eigen::Vector3d::Zero();
  Rng rng_;
};

// Board temperature truth: first-order lag towards the sunlit or eclipse temperature, weighted by the sun
// fraction (an orbit-periodic profile; docs/plant.md), exact discretisation.
class ThermalModel {
 public:
  explicit ThermalModel(const TemperatureConfig& config) : cfg_(config), t_K_(config.initial_K) {}
  void advance(double dt_s, double sunFraction);
  [[nodiscard]] double temperature_K() const { return t_K_; }

 private:
  TemperatureConfig cfg_;
  double t_K_;
};

// BMX160 temperature register: 0.002 K/LSB, 0 = 23 degC, with the +-2 K offset of the table.
class TemperatureSensorModel {
 public:
  TemperatureSensorModel(const TemperatureConfig& config, std::uint64_t seed, bool randomErrors);
  [[nodiscard]] TemperatureReading sample(double temperature_K, const FaultEffect& fault) const;
  [[nodiscard]] double offset_K() const { return offset_K_; }

 private:
  TemperatureConfig cfg_;
  double offset_K_ = 0.0;
};

// Panel normals in the order of SunSensorReading: +X, -X, +Y, -Y, +Z, -Z.
[[nodiscard]] const std::array<Eigen::Vector3d, kSunPanels>& sunPanelNormals_B();

// JNANAM eq. 76-80: per photodiode i = I_s cos(theta) for the Sun (within the +-60 deg field of view,
// times the visible sun fraction) plus I_s * albedoFraction * cos(theta_nadir) for albedo from nadir, then
// the shot noise (1 +- 0.01 w), w ~ Poisson(1).
class SunSensorModel {
 public:
  SunSensorModel(const SunSensorConfig& config, double solarFlux_W_m2, std::uint64_t seed, bool randomErrors);
  [[nodiscard]] SunSensorReading sample(const Eigen::Vector3d& sunDir_B, double sunFraction,
                                        const Eigen::Vector3d& nadir_B, double albedoFraction,
                                        const std::array<FaultEffect, kSunPanels>& faults);
  [[nodiscard]] double fullSunCurrent_A() const { return iS_; }

 private:
  SunSensorConfig cfg_;
  double iS_;
  double cosFov_;
  bool random_;
  Rng rng_;
};

class GnssModel {
 public:
  GnssModel(const GnssConfig& config, std::uint64_t seed, bool randomErrors);
  [[nodiscard]] GnssReading sample(const Eigen::Vector3d& r_E_m, const Eigen::Vector3d& v_E_mps, const FaultEffect& fault);

 private:
  GnssConfig cfg_;
  bool random_;
  Rng rng_;
};

// Piecewise-linear state-of-charge profile, held constant outside the given points.
[[nodiscard]] double batteryStateOfCharge(const BatteryConfig& config, double t_s);

}  // namespace adcs::plant
