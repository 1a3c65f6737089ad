#include "adcs/flight/sensor_processing.hpp"

#include <algorithm>
#include <cmath>

namespace adcs::flight {

const std::array<Vec3, 6>& photodiodeNormals_B() noexcept {
  static const std::array<Vec3, 6> kNormals = {Vec3{1, 0, 0},  Vec3{-1, 0, 0}, Vec3{0, 1, 0},
                                               Vec3{0, -1, 0}, Vec3{0, 0, 1},  Vec3{0, 0, -1}};
  return kNormals;
}

Vec3 medianOf(const std::array<Vec3, kMaxSamplesPerCycle>& samples, int count) noexcept {
  const int n = std::clamp(count, 1, kMaxSamplesPerCycle);
  Vec3 out;
  std::array<double, kMaxSamplesPerCycle> v{};
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = samples[static_cast<std::size_t>(i)][axis];
    // Insertion sort: n <= 8, and no std::sort (GCC 12 -Warray-bounds false positive on short arrays).
    for (int i = 1; i < n; ++i) {
      const double key = v[static_cast<std::size_t>(i)];
      int j = i - 1;
      while (j >= 0 && v[static_cast<std::size_t>(j)] > key) {
        v[static_cast<std::size_t>(j + 1)] = v[static_cast<std::size_t>(j)];
        --j;
      }
      v[static_cast<std::size_t>(j + 1)] = key;
    }
    const auto mid = static_cast<std::size_t>(n / 2);
    out[axis] = (n % 2 == 1) ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
  }
  return out;
}

Vec3 calibrate(const Vec3& x_S, const Vec3& offset, const Vec3& scale, const Vec3& misalignment_rad) noexcept {
  const Vec3 corrected = (x_S - offset).cwiseProduct(scale);
  return corrected + misalignment_rad.cross(corrected);
}

Vec3 combineFaces(const std::array<double, 6>& c, SunVectorMethod method) noexcept {
  Vec3 u;
  for (int axis = 0; axis < 3; ++axis) {
    const double plus = c[static_cast<std::size_t>(2 * axis)];
    const double minus = c[static_cast<std::size_t>(2 * axis + 1)];
    if (method == SunVectorMethod::OppositeFaceDifference) {
      u[axis] = plus - minus;  // eq. 81: (i1 - i4, i6 - i5, i2 - i3) in the seed's numbering
    } else {
      u[axis] = plus >= minus ? plus : -minus;  // eq. 2.38: the brighter face, signed
    }
  }
  return u;
}

SunVectorResult sunVectorFromCurrents(const std::array<double, 6>& current_A, const SensorParameters& p) noexcept {
  std::array<double, 6> normalised{};
  for (std::size_t i = 0; i < 6; ++i) {
    normalised[i] = (current_A[i] - p.cssDarkCurrent_A[i]) * p.cssScale[i] / p.cssFullSunCurrent_A;
  }
  const Vec3 u = combineFaces(normalised, p.sunVectorMethod);
  SunVectorResult r;
  r.intensity = u.norm();
  r.lit = std::isfinite(r.intensity) && r.intensity > p.cssSunThreshold && r.intensity > 1e-9;
  if (r.lit) r.sun_B = u / r.intensity;
  return r;
}

ProcessedSensors processSensors(const CycleInputs& in, const SensorParameters& p) noexcept {
  ProcessedSensors out;
  // Magnetometer: status, sample selection (newest or median), calibration, plausibility of |B|.
  const auto& mag = in.magnetometer;
  if (mag.status.usable() && mag.sampleCount > 0) {
    const int n = std::min(mag.sampleCount, kMaxSamplesPerCycle);
    const Vec3 raw = p.useMedian ? medianOf(mag.magField_S_T, n) : mag.magField_S_T[static_cast<std::size_t>(n - 1)];
    if (!raw.allFinite()) {
      out.nanInInputs = true;
    } else {
      out.magField_B_T = calibrate(raw, p.magOffset_T, p.magScale, p.magMisalignment_rad);
      const double b = out.magField_B_T.norm();
      out.magUsable = b >= p.magMinNorm_T && b <= p.magMaxNorm_T;
    }
  }
  // Gyro: saturation flags or a reading at the selected range make it unusable for estimation.
  const auto& gyro = in.gyro;
  if (gyro.status.usable() && gyro.sampleCount > 0) {
    const int n = std::min(gyro.sampleCount, kMaxSamplesPerCycle);
    const Vec3 raw = p.useMedian ? medianOf(gyro.omega_S_radps, n) : gyro.omega_S_radps[static_cast<std::size_t>(n - 1)];
    if (!raw.allFinite()) {
      out.nanInInputs = true;
    } else {
      out.gyroSaturated = gyro.saturated[0] || gyro.saturated[1] || gyro.saturated[2] ||
                          raw.cwiseAbs().maxCoeff() >= p.gyroSaturationFraction * gyro.range_radps;
      Vec3 offset = p.gyroOffset_radps;
      if (in.temperature.status.usable() && std::isfinite(in.temperature.temperature_K)) {
        offset += p.gyroTempCoeff_radpsPerK * (in.temperature.temperature_K - p.gyroRefTemperature_K);
      }
      out.omega_B_radps = calibrate(raw, offset, p.gyroScale, p.gyroMisalignment_rad);
      out.gyroUsable = !out.gyroSaturated && out.omega_B_radps.cwiseAbs().maxCoeff() <= p.gyroMaxRate_radps;
    }
  }
  out.temperatureUsable = in.temperature.status.usable() && std::isfinite(in.temperature.temperature_K);
  if (out.temperatureUsable) out.temperature_K = in.temperature.temperature_K;
  // Sun sensor.
  if (in.sunSensor.status.usable()) {
    bool finite = true;
    for (double c : in.sunSensor.current_A) finite = finite && std::isfinite(c);
    if (finite) {
      out.sunUsable = true;
      out.sun = sunVectorFromCurrents(in.sunSensor.current_A, p);
    } else {
      out.nanInInputs = true;
    }
  }
  out.gnssUsable = in.gnss.status.usable() && in.gnss.r_E_m.allFinite() && in.gnss.v_E_mps.allFinite() &&
                   in.gnss.r_E_m.norm() > p.gnssMinRadius_m;
  out.batteryUsable = in.battery.status.usable() && std::isfinite(in.battery.stateOfCharge);
  return out;
}

}  // namespace adcs::flight
