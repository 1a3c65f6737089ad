#include "adcs/plant/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "adcs/plant/attitude.hpp"

namespace adcs::plant {
namespace {
constexpr double kDegToRad = 0.017453292519943295;
constexpr double kSpecTemperature_K = 298.15;  // BMX160 table figures are "at T_A = 25 degC"
constexpr double kInt16Limit = 32767.0;

Eigen::Vector3d normal3(Rng& rng) { return Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()); }
}  // namespace

std::int16_t quantise(double value, double lsb, double limitLsb, bool& saturated) {
  saturated = false;
  if (!std::isfinite(value)) {
    saturated = true;
    return 0;
  }
  double n = std::nearbyint(value / lsb);
  if (n > limitLsb) {
    n = limitLsb;
    saturated = true;
  } else if (n < -limitLsb) {
    n = -limitLsb;
    saturated = true;
  }
  return static_cast<std::int16_t>(n);
}

// ------------------------------------------------------------------------------------------ magnetometer
MagnetometerModel::MagnetometerModel(const MagnetometerConfig& c, std::uint64_t seed, bool randomErrors)
    : cfg_(c), random_(randomErrors), rng_(seed, RngStream::Magnetometer) {
  if (!random_) return;
  Rng unit(seed, RngStream::MagnetometerUnit);
  Eigen::Vector3d theta, scale;
  for (int i = 0; i < 3; ++i) scale[i] = unit.uniformSymmetric(c.scaleErrorBound);
  for (int i = 0; i < 3; ++i) theta[i] = unit.uniformSymmetric(c.misalignmentBound_rad);
  for (int i = 0; i < 3; ++i) offset_[i] = unit.uniformSymmetric(c.zeroOffsetBound_T);
  for (int i = 0; i < 3; ++i) tempDrift_[i] = unit.uniform() < 0.5 ? -c.sensitivityTempDrift_per_K : c.sensitivityTempDrift_per_K;
  // A of eq. 71: small misalignment rotation (I - [theta x]) and scale errors on the diagonal.
  iPlusA_ = Eigen::Matrix3d::Identity() - skew(theta);
  iPlusA_.diagonal() += scale;
}

MagnetometerReading MagnetometerModel::sample(const Eigen::Vector3d& field_B_T, const Eigen::Vector3d& mtqDipole_B_Am2,
                                              double temperature_K, const FaultEffect& fault) {
  MagnetometerReading r;
  const Eigen::Vector3d atSensor = field_B_T + cfg_.mtqCoupling_T_per_Am2 * mtqDipole_B_Am2;
  Eigen::Matrix3d m = iPlusA_;
  m.diagonal() += tempDrift_ * (temperature_K - kSpecTemperature_K);
  Eigen::Vector3d b = m * atSensor + offset_ + fault.offset + fault.spike;  // eq. 71 + offsets
  if (random_) b += cfg_.noiseSigma_T * fault.noiseScale * normal3(rng_);
  for (int i = 0; i < 3; ++i) {
    bool sat = false;
    const double limit = std::min(kInt16Limit, std::floor(cfg_.range_T[i] / cfg_.resolution_T));
    r.raw[static_cast<std::size_t>(i)] = quantise(b[i], cfg_.resolution_T, limit, sat);
    r.saturated[static_cast<std::size_t>(i)] = sat;
    r.field_T[i] = static_cast<double>(r.raw[static_cast<std::size_t>(i)]) * cfg_.resolution_T;
  }
  r.valid = true;
  return r;
}

// ------------------------------------------------------------------------------------------ gyroscope
GyroscopeModel::GyroscopeModel(const GyroscopeConfig& c, std::uint64_t seed, bool randomErrors)
    : cfg_(c), random_(randomErrors), range_(c.range), rng_(seed, RngStream::Gyroscope) {
  if (!random_) return;
  Rng unit(seed, RngStream::GyroscopeUnit);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) iPlusA_(i, j) = unit.uniformSymmetric(c.crossAxisBound);  // 2 % cross-axis (table)
    }
  }
  for (int i = 0; i < 3; ++i) iPlusA_(i, i) += unit.uniformSymmetric(c.scaleErrorBound);
  for (int i = 0; i < 3; ++i) offset_[i] = unit.uniformSymmetric(c.zeroRateOffsetBound_radps);
  for (int i = 0; i < 3; ++i) offsetDrift_[i] = unit.uniformSymmetric(c.offsetTempDriftBound_radpsPerK);
  for (int i = 0; i < 3; ++i) sensDrift_[i] = unit.uniform() < 0.5 ? -c.sensitivityTempDrift_per_K : c.sensitivityTempDrift_per_K;
}

GyroscopeReading GyroscopeModel::sample(const Eigen::Vector3d& omega_B_radps, double temperature_K, double dt_s,
                                        const FaultEffect& fault) {
  GyroscopeReading r;
  const double dT = temperature_K - kSpecTemperature_K;
  Eigen::Matrix3d m = iPlusA_;
  m.diagonal() += sensDrift_ * dT;
  Eigen::Vector3d w = m * omega_B_radps + offset_ + offsetDrift_ * dT + fault.offset + fault.spike;
  if (random_ && dt_s > 0.0) {
    // White noise is band-limited by the sensor: the sample interval in eq. 74 is at least the 1 ms of the
    // BMX160's 1 kHz-class output filter, so very short advance() calls do not blow the noise up.
    dt_s = std::max(dt_s, 1e-3);
    const double su = cfg_.biasRandomWalk_radps2PerRtHz, sv = cfg_.arwDensity_radpsPerRtHz;
    const Eigen::Vector3d betaOld = beta_;
    beta_ += su * std::sqrt(dt_s) * normal3(rng_);                                   // eq. 75
    const double sigma = std::sqrt(sv * sv / dt_s + su * su * dt_s / 12.0);          // eq. 74
    w += 0.5 * (beta_ + betaOld) + sigma * fault.noiseScale * normal3(rng_);
  }
  r.range = range_;
  r.lsbPerDps = gyroLsbPerDps(range_);
  const double lsb_radps = kDegToRad / r.lsbPerDps;
  for (int i = 0; i < 3; ++i) {
    bool sat = false;
    r.raw[static_cast<std::size_t>(i)] = quantise(w[i], lsb_radps, kInt16Limit, sat);
    r.saturated[static_cast<std::size_t>(i)] = sat;
    r.rate_radps[i] = static_cast<double>(r.raw[static_cast<std::size_t>(i)]) * lsb_radps;
  }
  r.valid = true;
  return r;
}

// ------------------------------------------------------------------------------------------ temperature
void ThermalModel::advance(double dt_s, double sunFraction) {
  const double target = cfg_.eclipseTemperature_K + sunFraction * (cfg_.sunlitTemperature_K - cfg_.eclipseTemperature_K);
  const double phi = std::exp(-dt_s / cfg_.timeConstant_s);
  t_K_ = target + (t_K_ - target) * phi;
}

TemperatureSensorModel::TemperatureSensorModel(const TemperatureConfig& c, std::uint64_t seed, bool randomErrors)
    : cfg_(c) {
  if (!randomErrors) return;
  Rng unit(seed, RngStream::TemperatureUnit);
  offset_K_ = unit.uniformSymmetric(c.offsetBound_K);
}

TemperatureReading TemperatureSensorModel::sample(double temperature_K, const FaultEffect& fault) const {
  TemperatureReading r;
  bool sat = false;
  const double measured = temperature_K + offset_K_ + fault.offset.x() + fault.spike.x();
  r.raw = quantise(measured - cfg_.rawZero_K, cfg_.lsb_K, kInt16Limit, sat);
  r.temperature_K = cfg_.rawZero_K + static_cast<double>(r.raw) * cfg_.lsb_K;
  r.valid = true;
  return r;
}

// ------------------------------------------------------------------------------------------ sun sensors
const std::array<Eigen::Vector3d, kSunPanels>& sunPanelNormals_B() {
  static const std::array<Eigen::Vector3d, kSunPanels> kNormals{
      Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
      -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  return kNormals;
}

SunSensorModel::SunSensorModel(const SunSensorConfig& c, double flux, std::uint64_t seed, bool randomErrors)
    : cfg_(c), iS_(c.fullSunCurrent_A(flux)), cosFov_(std::cos(c.fieldOfViewHalfAngle_rad)), random_(randomErrors),
      rng_(seed, RngStream::SunSensor) {}

SunSensorReading SunSensorModel::sample(const Eigen::Vector3d& sunDir_B, double sunFraction,
                                        const Eigen::Vector3d& nadir_B, double albedo,
                                        const std::array<FaultEffect, kSunPanels>& faults) {
  SunSensorReading r;
  r.diodesPerPanel = cfg_.photodiodesPerPanel;
  const auto& normals = sunPanelNormals_B();
  for (std::size_t p = 0; p < static_cast<std::size_t>(kSunPanels); ++p) {
    const double cosSun = normals[p].dot(sunDir_B);        // eq. 77/78
    const double cosNadir = normals[p].dot(nadir_B);       // eq. 79
    const double iSun = cosSun >= cosFov_ ? iS_ * cosSun * sunFraction : 0.0;
    const double iAlbedo = cosNadir >= cosFov_ ? iS_ * albedo * cosNadir : 0.0;
    for (std::size_t d = 0; d < static_cast<std::size_t>(cfg_.photodiodesPerPanel); ++d) {
      double i = iSun + iAlbedo;
      if (random_) {
        const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
        const int w = rng_.poisson1();
        i *= 1.0 + sign * cfg_.shotNoiseFraction * faults[p].noiseScale * static_cast<double>(w);  // eq. 80
      }
      i += faults[p].offset.x() + faults[p].spike.x();
      r.current_A[p][d] = std::max(0.0, i);  // a photodiode current does not reverse
      r.valid[p][d] = true;
    }
  }
  return r;
}

// ------------------------------------------------------------------------------------------ GNSS
GnssModel::GnssModel(const GnssConfig& c, std::uint64_t seed, bool randomErrors)
    : cfg_(c), random_(randomErrors), rng_(seed, RngStream::Gnss) {}

GnssReading GnssModel::sample(const Eigen::Vector3d& r_E_m, const Eigen::Vector3d& v_E_mps, const FaultEffect& fault) {
  GnssReading g;
  g.r_E_m = r_E_m + fault.offset + fault.spike;
  g.v_E_mps = v_E_mps;
  if (random_) {
    g.r_E_m += cfg_.positionSigma_m * fault.noiseScale * normal3(rng_);
    g.v_E_mps += cfg_.velocitySigma_mps * fault.noiseScale * normal3(rng_);
  }
  g.valid = true;
  return g;
}

double batteryStateOfCharge(const BatteryConfig& c, double t_s) {
  const auto& p = c.profile;
  if (p.empty()) return 1.0;
  if (t_s <= p.front()[0]) return p.front()[1];
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (t_s < p[k][0]) {
      const double f = (t_s - p[k - 1][0]) / (p[k][0] - p[k - 1][0]);
      return p[k - 1][1] + f * (p[k][1] - p[k - 1][1]);
    }
  }
  return p.back()[1];
}

}  // namespace adcs::plant
