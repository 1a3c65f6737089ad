#pragma once
// Sensor processing (JNANAM "Sensor processing algorithms", "Coarse sun sensor filtering"):
// calibration S -> B, plausibility, optional median of the samples of a cycle, and the sun vector
// from the six photodiodes (eq. 81, or the Pegasus max-intensity rule eq. 2.38).
#include <array>

#include "adcs/flight/attitude.hpp"
#include "adcs/flight/cycle_io.hpp"
#include "adcs/flight/parameters.hpp"

namespace adcs::flight {

/// Body-frame unit normals of the photodiode faces, order +X, -X, +Y, -Y, +Z, -Z.
const std::array<Vec3, 6>& photodiodeNormals_B() noexcept;

/// Per-axis median of samples[0..count-1] (count >= 1); with an even count, the mean of the two middle.
Vec3 medianOf(const std::array<Vec3, kMaxSamplesPerCycle>& samples, int count) noexcept;

/// Calibration x_B = (I + [misalignment x]) diag(scale) (x_S - offset), the inverse of the
/// sensor model of eq. 71/72 with A = [misalignment x] (small angles).
Vec3 calibrate(const Vec3& x_S, const Vec3& offset, const Vec3& scale, const Vec3& misalignment_rad) noexcept;

struct SunVectorResult {
  bool lit{false};       // total intensity above the threshold
  double intensity{0.0}; // |u| / I_s with u the face combination; ~1 in full sun
  Vec3 sun_B{Vec3::Zero()};  // unit vector when lit
};

/// Face combination u (eq. 81: opposite faces subtracted; eq. 2.38: the brighter face per axis, signed)
/// from currents normalised to full sun. Shared with the MEKF sun measurement model.
Vec3 combineFaces(const std::array<double, 6>& normalisedCurrents, SunVectorMethod method) noexcept;

/// Sun vector from raw photodiode currents [A] (dark current removed, scaled, normalised by I_s).
SunVectorResult sunVectorFromCurrents(const std::array<double, 6>& current_A, const SensorParameters& p) noexcept;

struct ProcessedSensors {
  bool magUsable{false};
  Vec3 magField_B_T{Vec3::Zero()};
  bool gyroUsable{false};
  bool gyroSaturated{false};
  Vec3 omega_B_radps{Vec3::Zero()};  // calibrated, temperature-compensated, bias NOT removed
  bool sunUsable{false};             // sensor valid and fresh (may still be dark)
  SunVectorResult sun{};
  bool gnssUsable{false};
  bool temperatureUsable{false};
  double temperature_K{0.0};          // IMU board temperature when usable
  bool batteryUsable{false};
  bool nanInInputs{false};
};

/// Run the whole sensor stage for one cycle.
ProcessedSensors processSensors(const CycleInputs& in, const SensorParameters& p) noexcept;

}  // namespace adcs::flight
