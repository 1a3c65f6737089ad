#include "adcs/plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "adcs/plant/actuators.hpp"
#include "adcs/plant/disturbances.hpp"
#include "adcs/plant/environment.hpp"
#include "adcs/plant/rigid_body.hpp"
#include "adcs/plant/sensors.hpp"

namespace adcs::plant {

namespace {
constexpr double kNsToS = 1e-9;

bool active(double t_s, double start_s, double end_s) { return t_s >= start_s && t_s < end_s; }

EnvironmentSample lerp(const EnvironmentSample& a, const EnvironmentSample& b, double f) {
  EnvironmentSample s;
  s.r_I_m = a.r_I_m + f * (b.r_I_m - a.r_I_m);
  s.v_I_mps = a.v_I_mps + f * (b.v_I_mps - a.v_I_mps);
  s.magField_I_T = a.magField_I_T + f * (b.magField_I_T - a.magField_I_T);
  s.sunDir_I = (a.sunDir_I + f * (b.sunDir_I - a.sunDir_I)).normalized();
  s.sunFraction = a.sunFraction + f * (b.sunFraction - a.sunFraction);
  s.dcm_EI = f < 0.5 ? a.dcm_EI : b.dcm_EI;  // not used inside the integration
  return s;
}
}  // namespace

class PlantImpl {
 public:
  PlantImpl(const PlantConfig& c, std::shared_ptr<const Ephemeris> eph)
      : cfg(c), ephemeris(std::move(eph)), body(c.spacecraft.mass.inertia_B_kgm2),
        faces(boxSurfaces(c.spacecraft.geometry)), residual(c.spacecraft.disturbances, c.seed),
        torqueNoise(c.spacecraft.disturbances, c.seed),
        mag(c.spacecraft.sensors.magnetometer, c.seed, c.models.sensorNoise),
        gyro(c.spacecraft.sensors.gyroscope, c.seed, c.models.sensorNoise),
        thermal(c.spacecraft.sensors.temperature),
        tempSensor(c.spacecraft.sensors.temperature, c.seed, c.models.sensorNoise),
        sun(c.spacecraft.sensors.sunSensor, c.spacecraft.environment.solarFlux_W_m2, c.seed, c.models.sensorNoise),
        gnss(c.spacecraft.sensors.gnss, c.seed, c.models.sensorNoise), faultRng(c.seed, RngStream::Faults),
        stuckDuty(c.actuatorFaults.size()), lastDuty(c.spacecraft.actuators.coils.size(), 0.0) {
    state.q_BI = quatNormalized(c.initial.q_BI);
    state.omega_BI_B_radps = c.initial.omega_BI_B_radps;
    env = ephemeris->at(0);
    jd0 = epochJulianDate(c.epoch).value_or(0.0);
    pressure = c.spacecraft.environment.solarFlux_W_m2 / c.spacecraft.environment.speedOfLight_mps;
    truth.coilCurrent_A.assign(c.spacecraft.actuators.coils.size(), 0.0);
    truth.coilPower_W.assign(c.spacecraft.actuators.coils.size(), 0.0);
    computeActuators(MtqCommand{}, 0.0);
    fillTruth();
    sampleSensors(static_cast<double>(c.integration.controlPeriod_ns) * kNsToS);
  }

  // ------------------------------------------------------------------ actuators
  void computeActuators(const MtqCommand& cmd, double t_s) {
    const auto& coils = cfg.spacecraft.actuators.coils;
    const double pwmPeriod = 1.0 / cfg.spacecraft.actuators.pwmFrequency_Hz;
    dipole_B_Am2.setZero();
    truth.totalCoilPower_W = 0.0;
    bool anySat = false, anyOver = false;
    for (std::size_t k = 0; k < coils.size(); ++k) {
      const CoilConfig& coil = coils[k];
      const auto ch = static_cast<std::size_t>(coil.axis);
      double duty = cmd.duty[ch];
      if (!std::isfinite(duty)) duty = 0.0;
      if ((cmd.enableMask & (1U << ch)) == 0U || !cfg.models.magnetorquers) duty = 0.0;
      for (std::size_t f = 0; f < cfg.actuatorFaults.size(); ++f) {
        const ActuatorFault& af = cfg.actuatorFaults[f];
        if (static_cast<std::size_t>(af.coil) != k) continue;
        if (!active(t_s, af.start_s, af.end_s)) {
          stuckDuty[f].reset();
          continue;
        }
        if (af.kind == ActuatorFaultKind::Open) {
          duty = 0.0;
        } else {
          // The driver freezes the output it applied before the fault (or the scenario's duty).
          if (!stuckDuty[f]) stuckDuty[f] = af.stuckDuty.value_or(lastDuty[k]);
          duty = *stuckDuty[f];
        }
      }
      duty = std::clamp(duty, -1.0, 1.0);
      lastDuty[k] = duty;
      const CoilOutput out = coilOutput(coil, duty, pwmPeriod);
      dipole_B_Am2[coil.axis] += out.dipole_Am2;
      truth.coilCurrent_A[k] = out.current_A;
      truth.coilPower_W[k] = out.power_W;
      truth.totalCoilPower_W += out.power_W;
      anySat = anySat || out.saturated;
      anyOver = anyOver || out.overRated;
    }
    if (anySat) ++counters.coilSaturated;
    if (anyOver) ++counters.coilOverRated;
  }

  // ------------------------------------------------------------------ torques
  DisturbanceTorques torques(const EnvironmentSample& e, const Quat& q, const Eigen::Vector3d& residualDipole,
                             const Eigen::Vector3d& noise) const {
    DisturbanceTorques t;
    const Eigen::Matrix3d dcm_BI = dcmFromQuat(q);
    const Eigen::Vector3d b_B_T = dcm_BI * e.magField_I_T;
    const auto& sc = cfg.spacecraft;
    const double radius = e.r_I_m.norm();
    if (cfg.models.gravityGradient) {
      const Eigen::Vector3d nadir_B = -(dcm_BI * e.r_I_m) / radius;
      t.gravityGradient_B_Nm = gravityGradientTorque(sc.environment.mu(), nadir_B, radius, sc.mass.inertia_B_kgm2);
    }
    if (cfg.models.aerodynamic) {
      const double rho = atmosphereDensity(sc.environment, radius - sc.environment.earthRadius_m);
      t.aerodynamic_B_Nm = aerodynamicTorque(faces, rho, sc.disturbances.dragCoefficient, dcm_BI * e.v_I_mps);
    }
    if (cfg.models.solarPressure) {
      t.solarPressure_B_Nm = solarPressureTorque(faces, pressure, sc.disturbances.srpReflectionCoefficient,
                                              dcm_BI * e.sunDir_I, e.sunFraction);
    }
    if (cfg.models.residualDipole) t.residualDipole_B_Nm = residualDipole.cross(b_B_T);  // eq. 61
    if (cfg.models.torqueNoise) t.noise_B_Nm = noise;
    t.magnetorquer_B_Nm = dipole_B_Am2.cross(b_B_T);  // Pegasus eq. 2.26
    return t;
  }

  // ------------------------------------------------------------------ integration
  void advance(std::int64_t dt_ns, const MtqCommand& cmd) {
    if (dt_ns <= 0) return;
    for (double d : cmd.duty) {
      if (!std::isfinite(d)) ++counters.nonFiniteCommand;
      else if (std::abs(d) > 1.0) ++counters.dutyClipped;
    }
    std::int64_t remaining = dt_ns;
    while (remaining > 0) {
      const std::int64_t chunk = std::min(remaining, cfg.integration.controlPeriod_ns);
      EnvironmentSample envEnd = ephemeris->at(t_ns + chunk);
      if (!envEnd.ok) {
        ++counters.environmentFailures;
        envEnd = env;  // hold the last good environment; counted
      }
      integrateChunk(chunk, cmd, envEnd);
      env = envEnd;
      remaining -= chunk;
    }
    fillTruth();
    sampleSensors(static_cast<double>(dt_ns) * kNsToS);
  }

  void integrateChunk(std::int64_t chunk_ns, const MtqCommand& cmd, const EnvironmentSample& envEnd) {
    const EnvironmentSample envStart = env;
    const std::int64_t chunkStart = t_ns;
    std::int64_t done = 0;
    while (done < chunk_ns) {
      const std::int64_t h_ns = std::min(cfg.integration.step_ns, chunk_ns - done);
      const double h = static_cast<double>(h_ns) * kNsToS;
      const double tStart_s = static_cast<double>(t_ns) * kNsToS;
      computeActuators(cmd, tStart_s);
      const Eigen::Vector3d mRes = residual.dipole_B_Am2();
      const Eigen::Vector3d noise = torqueNoise.at(t_ns);
      bool first = true;
      const double chunkLen = static_cast<double>(chunk_ns);
      auto torqueFn = [&](double t, const Quat& q, const Eigen::Vector3d&) -> Eigen::Vector3d {
        const double f = (t - static_cast<double>(chunkStart) * kNsToS) / (chunkLen * kNsToS);
        const EnvironmentSample e = lerp(envStart, envEnd, f);
        const DisturbanceTorques tq = torques(e, q, mRes, noise);
        if (first) {
          truth.torques = tq;
          first = false;
        }
        return tq.disturbanceSum() + tq.magnetorquer_B_Nm;
      };
      state = body.rk4Step(state, tStart_s, h, torqueFn);
      residual.advance(h);
      done += h_ns;
      t_ns += h_ns;
    }
    thermal.advance(static_cast<double>(chunk_ns) * kNsToS, 0.5 * (envStart.sunFraction + envEnd.sunFraction));
  }

  // ------------------------------------------------------------------ truth and sensors
  void fillTruth() {
    const auto& scEnv = cfg.spacecraft.environment;
    truth.t_ns = t_ns;
    truth.julianDateUtc = jd0 + static_cast<double>(t_ns) * kNsToS / 86400.0;
    truth.q_BI = state.q_BI;
    truth.omega_BI_B_radps = state.omega_BI_B_radps;
    truth.r_I_m = env.r_I_m;
    truth.v_I_mps = env.v_I_mps;
    truth.r_E_m = env.dcm_EI * env.r_I_m;
    // v_E_mps = dcm_EI (v_I_mps - omega_E x r_I_m), Earth rate about z (astro kEarthRotationRate).
    truth.v_E_mps = env.dcm_EI * (env.v_I_mps - Eigen::Vector3d(0.0, 0.0, 7.292115146706979e-5).cross(env.r_I_m));
    truth.altitude_m = env.r_I_m.norm() - scEnv.earthRadius_m;
    truth.atmosphereDensity_kg_m3 = atmosphereDensity(scEnv, truth.altitude_m);
    const Eigen::Matrix3d dcm_BI = dcmFromQuat(state.q_BI);
    truth.magField_I_T = env.magField_I_T;
    truth.magField_B_T = dcm_BI * env.magField_I_T;
    truth.sunDir_I = env.sunDir_I;
    truth.sunDir_B = dcm_BI * env.sunDir_I;
    truth.sunFraction = env.sunFraction;
    truth.albedoFraction = cfg.models.albedo ? albedoFraction(scEnv, env.r_I_m, env.sunDir_I) : 0.0;
    truth.dipole_B_Am2 = dipole_B_Am2;
    truth.residualDipole_B_Am2 = cfg.models.residualDipole ? residual.dipole_B_Am2() : Eigen::Vector3d::Zero();
    truth.temperature_K = thermal.temperature_K();
    truth.batteryStateOfCharge = batteryStateOfCharge(cfg.spacecraft.sensors.battery, static_cast<double>(t_ns) * kNsToS);
    truth.kineticEnergy_J = body.kineticEnergy(state.omega_BI_B_radps);
    truth.angularMomentum_I_Nms = body.angularMomentum_I_Nms(state);
  }

  FaultEffect faultEffect(SensorId id, int panel, double t_s) {
    FaultEffect e;
    for (const SensorFault& f : cfg.sensorFaults) {
      if (f.sensor != id || !active(t_s, f.start_s, f.end_s)) continue;
      if (id == SensorId::SunSensor && f.panel >= 0 && f.panel != panel) continue;
      switch (f.kind) {
        case SensorFaultKind::Off: e.off = true; break;
        case SensorFaultKind::Stuck: e.stuck = true; break;
        case SensorFaultKind::Offset: e.offset += f.value; break;
        case SensorFaultKind::NoiseScale: e.noiseScale *= f.value.x(); break;
        case SensorFaultKind::Spike:
          if (faultRng.bernoulli(f.probability)) {
            for (int i = 0; i < 3; ++i) e.spike[i] += (faultRng.uniform() < 0.5 ? -1.0 : 1.0) * f.value[i];
          }
          break;
        case SensorFaultKind::Intermittent:
          if (faultRng.bernoulli(f.probability)) e.dropout = true;
          break;
      }
    }
    return e;
  }

  template <typename Reading>
  static void applyValidity(Reading& fresh, const Reading& previous, const FaultEffect& e) {
    if (e.stuck) fresh = previous;
    if (e.off || e.dropout) fresh.valid = false;
  }

  void sampleSensors(double dt_s) {
    const double t_s = static_cast<double>(t_ns) * kNsToS;
    SensorReadings next;
    next.t_ns = t_ns;
    const double temp = thermal.temperature_K();
    {
      const FaultEffect e = faultEffect(SensorId::Magnetometer, -1, t_s);
      next.magnetometer = mag.sample(truth.magField_B_T, dipole_B_Am2, temp, e);
      applyValidity(next.magnetometer, readings.magnetometer, e);
    }
    {
      const FaultEffect e = faultEffect(SensorId::Gyroscope, -1, t_s);
      next.gyroscope = gyro.sample(state.omega_BI_B_radps, temp, dt_s, e);
      applyValidity(next.gyroscope, readings.gyroscope, e);
    }
    {
      const FaultEffect e = faultEffect(SensorId::Temperature, -1, t_s);
      next.temperature = tempSensor.sample(temp, e);
      applyValidity(next.temperature, readings.temperature, e);
    }
    {
      std::array<FaultEffect, kSunPanels> effects;
      for (int p = 0; p < kSunPanels; ++p) effects[static_cast<std::size_t>(p)] = faultEffect(SensorId::SunSensor, p, t_s);
      const Eigen::Vector3d nadir_B = -(dcmFromQuat(state.q_BI) * env.r_I_m).normalized();
      next.sunSensor = sun.sample(truth.sunDir_B, truth.sunFraction, nadir_B, truth.albedoFraction, effects);
      for (std::size_t p = 0; p < static_cast<std::size_t>(kSunPanels); ++p) {
        const FaultEffect& e = effects[p];
        if (e.stuck) {
          next.sunSensor.current_A[p] = readings.sunSensor.current_A[p];
          next.sunSensor.valid[p] = readings.sunSensor.valid[p];
        }
        if (e.off || e.dropout) next.sunSensor.valid[p] = {false, false};
      }
    }
    {
      const FaultEffect e = faultEffect(SensorId::Gnss, -1, t_s);
      next.gnss = gnss.sample(truth.r_E_m, truth.v_E_mps, e);
      applyValidity(next.gnss, readings.gnss, e);
    }
    {
      const FaultEffect e = faultEffect(SensorId::Battery, -1, t_s);
      next.battery.valid = true;
      next.battery.stateOfCharge = std::clamp(truth.batteryStateOfCharge + e.offset.x() + e.spike.x(), 0.0, 1.0);
      applyValidity(next.battery, readings.battery, e);
    }
    readings = next;
  }

  PlantConfig cfg;
  std::shared_ptr<const Ephemeris> ephemeris;
  RigidBody body;
  BoxSurfaces faces;
  ResidualDipole residual;
  TorqueNoise torqueNoise;
  MagnetometerModel mag;
  GyroscopeModel gyro;
  ThermalModel thermal;
  TemperatureSensorModel tempSensor;
  SunSensorModel sun;
  GnssModel gnss;
  Rng faultRng;
  std::vector<std::optional<double>> stuckDuty;
  std::vector<double> lastDuty;  // per coil, the duty applied in the previous substep
  RigidState state;
  EnvironmentSample env;
  Eigen::Vector3d dipole_B_Am2 = Eigen::Vector3d::Zero();
  double jd0 = 0.0;
  double pressure = 0.0;
  std::int64_t t_ns = 0;
  Truth truth;
  SensorReadings readings;
  PlantCounters counters;
};

// ---------------------------------------------------------------------------------------------- Plant
tl::expected<Plant, ConfigError> Plant::create(const PlantConfig& config) {
  if (auto v = validate(config); !v) return tl::unexpected(v.error());
  auto eph = makeAstroEphemeris(config);
  if (!eph) return tl::unexpected(eph.error());
  return Plant(std::make_unique<PlantImpl>(config, std::move(*eph)));
}

tl::expected<Plant, ConfigError> Plant::create(const PlantConfig& config, std::shared_ptr<const Ephemeris> ephemeris) {
  if (auto v = validate(config); !v) return tl::unexpected(v.error());
  if (!ephemeris) return tl::unexpected(ConfigError{"", "no ephemeris given"});
  if (!ephemeris->at(0).ok) return tl::unexpected(ConfigError{"orbit", "environment models fail at the epoch"});
  return Plant(std::make_unique<PlantImpl>(config, std::move(ephemeris)));
}

Plant::Plant(std::unique_ptr<PlantImpl> impl) : impl_(std::move(impl)) {}
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;
Plant::Plant(const Plant& other) : impl_(std::make_unique<PlantImpl>(*other.impl_)) {}
Plant& Plant::operator=(const Plant& other) {
  if (this != &other) impl_ = std::make_unique<PlantImpl>(*other.impl_);
  return *this;
}
Plant::~Plant() = default;

void Plant::advance(std::int64_t dt_ns, const MtqCommand& command) { impl_->advance(dt_ns, command); }
void Plant::advance(const MtqCommand& command) { impl_->advance(impl_->cfg.integration.controlPeriod_ns, command); }
void Plant::setGyroRange(GyroRange range) { impl_->gyro.setRange(range); }
const Truth& Plant::truth() const { return impl_->truth; }
const SensorReadings& Plant::sensors() const { return impl_->readings; }
const PlantCounters& Plant::counters() const { return impl_->counters; }
const PlantConfig& Plant::config() const { return impl_->cfg; }

}  // namespace adcs::plant
