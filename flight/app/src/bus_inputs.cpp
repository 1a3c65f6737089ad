#include "adcs/fsw/bus_inputs.hpp"

#include <cmath>

#include "adcs/protocol/fault_counter_frame.hpp"

namespace adcs::fsw {
namespace p = adcs::protocol;
namespace f = adcs::flight;

f::Mode toFlightMode(p::AdcsMode m) {
  switch (m) {
    case p::AdcsMode::Standby: return f::Mode::Standby;
    case p::AdcsMode::Detumbling: return f::Mode::Detumbling;
    case p::AdcsMode::Nominal: return f::Mode::Nominal;
    case p::AdcsMode::Safe: return f::Mode::Safe;
  }
  return f::Mode::Standby;
}

p::AdcsMode toWireMode(f::Mode m) {
  switch (m) {
    case f::Mode::Standby: return p::AdcsMode::Standby;
    case f::Mode::Detumbling: return p::AdcsMode::Detumbling;
    case f::Mode::Nominal: return p::AdcsMode::Nominal;
    case f::Mode::Safe: return p::AdcsMode::Safe;
  }
  return p::AdcsMode::Standby;
}

std::optional<unsigned> BusInputs::pdoBit(const p::Message& m) {
  if (std::holds_alternative<p::MagnetometerSample>(m)) return kPdoMagnetometer;
  if (std::holds_alternative<p::GyroSample>(m)) return kPdoGyroscope;
  if (std::holds_alternative<p::ImuTemperature>(m)) return kPdoTemperature;
  if (const auto* g = std::get_if<p::SunSensorGroup>(&m)) return kPdoSunGroup0 + std::min<unsigned>(g->group, 2u);
  return std::nullopt;
}

std::optional<std::uint8_t> BusInputs::pdoCounter(const p::Message& m) {
  if (const auto* x = std::get_if<p::MagnetometerSample>(&m)) return x->syncCounter;
  if (const auto* x = std::get_if<p::GyroSample>(&m)) return x->syncCounter;
  if (const auto* x = std::get_if<p::ImuTemperature>(&m)) return x->syncCounter;
  if (const auto* x = std::get_if<p::SunSensorGroup>(&m)) return x->syncCounter;
  return std::nullopt;
}

void BusInputs::storePdo(const p::Message& m) {
  if (const auto* x = std::get_if<p::MagnetometerSample>(&m)) {
    mag_ = *x;
  } else if (const auto* g = std::get_if<p::GyroSample>(&m)) {
    gyro_ = *g;
  } else if (const auto* t = std::get_if<p::ImuTemperature>(&m)) {
    temp_ = *t;
  } else if (const auto* s = std::get_if<p::SunSensorGroup>(&m)) {
    sun_[std::min<std::size_t>(s->group, 2)] = *s;
  }
}

void BusInputs::storeSlow(const p::Message& m) {
  if (const auto* a = std::get_if<p::GnssAxisState>(&m)) {
    if (auto fix = gnssAssembler_.add(*a)) {
      gnss_ = *fix;
      gnssFresh_ = true;
    }
  } else if (const auto* b = std::get_if<p::BatteryState>(&m)) {
    battery_ = *b;
    batteryFresh_ = true;
  }
}

void BusInputs::newCycle() {
  gnssFresh_ = false;
  batteryFresh_ = false;
}

f::CycleInputs BusInputs::build(const ClosedCycle& cycle, const f::MissionTime& time, bool bmxAlive,
                                bool sunEpsAlive, bool gnssAlive) {
  f::CycleInputs in{};
  in.time = time;
  const auto has = [&](unsigned bit) { return (cycle.receivedMask & (1u << bit)) != 0u; };

  in.magnetometer.status.stale = !has(kPdoMagnetometer);
  in.magnetometer.status.valid = bmxAlive && has(kPdoMagnetometer) && mag_.status.valid;
  if (has(kPdoMagnetometer)) {
    in.magnetometer.magField_S_T[0] = f::Vec3(mag_.magField_S_T[0], mag_.magField_S_T[1], mag_.magField_S_T[2]);
    in.magnetometer.sampleCount = 1;
  }

  in.gyro.status.stale = !has(kPdoGyroscope);
  in.gyro.status.valid = bmxAlive && has(kPdoGyroscope) && gyro_.status.valid;
  if (has(kPdoGyroscope)) {
    in.gyro.omega_S_radps[0] = f::Vec3(gyro_.omega_S_radps[0], gyro_.omega_S_radps[1], gyro_.omega_S_radps[2]);
    in.gyro.sampleCount = 1;
    in.gyro.range_radps = p::gyroFullScale_radps(gyro_.range);
    // The wire has one saturation bit per frame; attribute it to the axes at (or within 1 % of) full scale.
    for (std::size_t i = 0; i < 3; ++i) {
      in.gyro.saturated[i] = gyro_.status.saturated && std::abs(gyro_.omega_S_radps[i]) >= 0.99 * in.gyro.range_radps;
    }
  }

  in.temperature.status.stale = !has(kPdoTemperature);
  in.temperature.status.valid = bmxAlive && has(kPdoTemperature) && temp_.status.valid;
  in.temperature.temperature_K = temp_.temperature_K;

  const bool sunAll = has(kPdoSunGroup0) && has(kPdoSunGroup1) && has(kPdoSunGroup2);
  in.sunSensor.status.stale = !sunAll;
  bool sunValid = sunAll && sunEpsAlive;
  for (int face = 0; face < 6 && sunAll; ++face) {
    // Primary photodiode of the face, the redundant one when the primary is not available
    // (JNANAM "Coarse Sun Sensor": two diodes per face, one for redundancy).
    std::optional<double> value;
    for (int k = 0; k < 2 && !value; ++k) {
      const int diode = p::photodiodeIndex(static_cast<p::Panel>(face), k);
      const auto& g = sun_[static_cast<std::size_t>(diode / p::kPhotodiodesPerGroup)];
      value = g.current[static_cast<std::size_t>(diode % p::kPhotodiodesPerGroup)];
    }
    if (!value) sunValid = false;
    in.sunSensor.current_A[static_cast<std::size_t>(face)] = value.value_or(0.0);
  }
  for (const auto& g : sun_) sunValid = sunValid && g.status.valid;
  in.sunSensor.status.valid = sunValid;

  if (gnss_) {
    in.gnss.r_E_m = f::Vec3(gnss_->r_E_m[0], gnss_->r_E_m[1], gnss_->r_E_m[2]);
    in.gnss.v_E_mps = f::Vec3(gnss_->v_E_mps[0], gnss_->v_E_mps[1], gnss_->v_E_mps[2]);
  }
  in.gnss.status.stale = !gnssFresh_;
  in.gnss.status.valid = gnssAlive && gnss_.has_value() && gnss_->fixValid;

  if (battery_) in.battery.stateOfCharge = battery_->stateOfCharge;
  in.battery.status.stale = !batteryFresh_;
  in.battery.status.valid = sunEpsAlive && battery_.has_value() && battery_->flags.valid;
  return in;
}

void encodeCycleOutputs(const f::CycleOutputs& out, std::uint8_t counter, bool coilsAllowed, bool slow,
                        const p::AdcsFaultCounts& c, std::vector<p::CanFrame>& frames) {
  p::AdcsAttitudeEstimate att;
  const f::Quat qb = f::positiveScalar(f::normalized(out.q_BI));
  att.q_BI = {qb.w, qb.x, qb.y, qb.z};
  frames.push_back(p::encode(att));

  p::AdcsRateEstimate rate;
  rate.omega_BI_B_radps = {out.omega_BI_B_radps.x(), out.omega_BI_B_radps.y(), out.omega_BI_B_radps.z()};
  rate.mode = toWireMode(out.mode);
  rate.eclipse = out.eclipse;
  rate.estimateValid = out.estimatorState == f::EstimatorState::Running;
  rate.controlActive = coilsAllowed && out.enableMask != 0;
  rate.syncCounter = counter;
  frames.push_back(p::encode(rate));

  p::AdcsGyroBias bias;
  bias.gyroBias_B_radps = {out.gyroBias_B_radps.x(), out.gyroBias_B_radps.y(), out.gyroBias_B_radps.z()};
  bias.sensorValidity.magnetometer = (out.sensorValidity & f::kSensorMag) != 0;
  bias.sensorValidity.gyroscope = (out.sensorValidity & f::kSensorGyro) != 0;
  bias.sensorValidity.sunSensor = (out.sensorValidity & f::kSensorSun) != 0;
  bias.sensorValidity.gnss = (out.sensorValidity & f::kSensorGnss) != 0;
  bias.sensorValidity.imuTemperature = (out.sensorValidity & f::kSensorTemperature) != 0;
  bias.sensorValidity.battery = (out.sensorValidity & f::kSensorBattery) != 0;
  bias.syncCounter = counter;
  frames.push_back(p::encode(bias));

  p::AdcsAttitudeError err;
  // Rotation vector of q_BT (estimated body w.r.t. the commanded target), components in B.
  {
    const f::Vec3 e = f::toRotationVector(out.q_BT);
    err.attitudeError_B_rad = {e.x(), e.y(), e.z()};
  }
  err.referenceValid = out.mode == f::Mode::Nominal;
  err.torqueSaturated = (out.diagnostics & f::kDiagDipoleSaturated) != 0;
  err.syncCounter = counter;
  frames.push_back(p::encode(err));

  if (slow) {
    frames.push_back(p::encodeAdcsFaultCounters(c, counter));

    // TPDO7 (docs/icd.md "0x3D0 AdcsResidualDipole"): sent whether or not estimation is enabled.
    p::AdcsResidualDipole rd;
    const f::Vec3& m = out.residualDipoleEstimate_B_Am2;
    rd.dipole_B_Am2 = {m.x(), m.y(), m.z()};
    rd.estimationEnabled = out.residualEstimationEnabled;
    rd.estimateActive = out.residualEstimateActive;
    rd.sigma_Am2 = out.residualEstimateActive ? out.residualDipoleSigma_B_Am2.maxCoeff() : std::nan("");
    rd.syncCounter = counter;
    frames.push_back(p::encode(rd));
  }

  p::MtqCommand cmd;
  for (std::size_t i = 0; i < 3; ++i) {
    const bool on = coilsAllowed && (out.enableMask & (1u << i)) != 0u && std::isfinite(out.dutyFraction[i]);
    cmd.enabled[i] = on;
    cmd.duty[i] = on ? out.dutyFraction[i] : 0.0;
  }
  cmd.syncCounter = counter;
  frames.push_back(p::encode(cmd));
}

}  // namespace adcs::fsw
