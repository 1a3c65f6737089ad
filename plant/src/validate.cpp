// validate(): every value the models rely on, with the TOML key it comes from (docs/plant.md schema).
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "adcs/plant/plant.hpp"

namespace adcs::plant {
namespace {
using Err = tl::unexpected<ConfigError>;
Err fail(std::string key, std::string reason) { return Err(ConfigError{std::move(key), std::move(reason)}); }
bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }
}  // namespace

tl::expected<void, ConfigError> validate(const PlantConfig& c) {
  const SpacecraftConfig& s = c.spacecraft;
  if (!(s.mass.mass_kg > 0.0)) return fail("mass.mass_kg", "must be > 0");
  const Eigen::Matrix3d& j = s.mass.inertia_B_kgm2;
  if (!finite(j)) return fail("mass.inertia_kg_m2", "must be finite");
  if ((j - j.transpose()).cwiseAbs().maxCoeff() > 1e-12 * j.cwiseAbs().maxCoeff())
    return fail("mass.inertia_kg_m2", "must be symmetric");
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j).eigenvalues();
  if (!(ev.minCoeff() > 0.0)) return fail("mass.inertia_kg_m2", "must be positive definite");
  // Triangle inequality of principal moments (a physical body).
  if (ev[0] + ev[1] < ev[2] * (1.0 - 1e-9)) return fail("mass.inertia_kg_m2", "principal moments violate the triangle inequality");
  if (!(s.geometry.size_m.minCoeff() > 0.0) || !s.geometry.size_m.allFinite()) return fail("geometry.size_m", "all edges must be > 0");
  if (!s.geometry.centreOfMass_m.allFinite()) return fail("geometry.centre_of_mass_m", "must be finite");
  if (!s.geometry.geometricCentre_m.allFinite()) return fail("geometry.geometric_centre_m", "must be finite");
  if ((s.geometry.geometricCentreFromCom_B_m().cwiseAbs() - 0.5 * s.geometry.size_m).maxCoeff() > 0.0)
    return fail("geometry.centre_of_mass_m", "centre of mass lies outside the body");

  const EnvironmentConstants& e = s.environment;
  if (!(e.earthRadius_m > 6.0e6 && e.earthRadius_m < 6.5e6)) return fail("environment.earth_radius_m", "must be within 6000..6500 km");
  if (!(e.gravitationalConstant > 0.0)) return fail("environment.gravitational_constant", "must be > 0");
  if (!(e.earthMass_kg > 0.0)) return fail("environment.earth_mass_kg", "must be > 0");
  if (!(e.solarFlux_W_m2 >= 0.0)) return fail("environment.solar_flux_W_m2", "must be >= 0");
  if (!(e.speedOfLight_mps > 0.0)) return fail("environment.speed_of_light_m_s", "must be > 0");
  if (!(e.atmosphereDensity0_kg_m3 >= 0.0)) return fail("environment.atmosphere_density0_kg_m3", "must be >= 0");
  if (!(e.atmosphereScaleHeight_m > 0.0)) return fail("environment.atmosphere_scale_height_m", "must be > 0");
  if (!std::isfinite(e.atmosphereReferenceAltitude_m)) return fail("environment.atmosphere_reference_altitude_m", "must be finite");
  if (!(e.albedoReflectivity >= 0.0 && e.albedoReflectivity <= 1.0)) return fail("environment.albedo_reflectivity", "must be in [0, 1]");

  const DisturbanceParams& d = s.disturbances;
  if (!(d.dragCoefficient >= 0.0 && d.dragCoefficient < 10.0)) return fail("disturbances.drag_coefficient", "must be in [0, 10)");
  if (!(d.srpReflectionCoefficient >= 0.0 && d.srpReflectionCoefficient <= 1.0)) return fail("disturbances.srp_reflection_coefficient", "must be in [0, 1] (JNANAM eq. 60)");
  if (!d.residualDipoleConst_B_Am2.allFinite()) return fail("disturbances.residual_dipole_const_Am2", "must be finite");
  if (!(d.residualDipoleVarFraction >= 0.0 && d.residualDipoleVarFraction <= 1.0)) return fail("disturbances.residual_dipole_var_fraction", "must be in [0, 1] (eq. 63 bound)");
  if (!(d.residualDipoleVarTimeConstant_s > 0.0)) return fail("disturbances.residual_dipole_var_time_constant_s", "must be > 0");
  if (!(d.torqueNoisePsd_N2m2_Hz >= 0.0)) return fail("disturbances.torque_noise_psd_N2m2_Hz", "must be >= 0");
  if (!(d.torqueNoiseSampleTime_s >= 1e-3)) return fail("disturbances.torque_noise_sample_time_s", "must be >= 1 ms");

  const ActuatorConfig& a = s.actuators;
  if (!(a.pwmFrequency_Hz > 0.0)) return fail("actuators.pwm_frequency_Hz", "must be > 0");
  for (std::size_t k = 0; k < a.coils.size(); ++k) {
    const CoilConfig& coil = a.coils[k];
    const std::string key = "actuators.coil[" + std::to_string(k) + "].";
    if (coil.axis < 0 || coil.axis > 2) return fail(key + "axis", "must be x, y or z");
    if (coil.polarity != 1.0 && coil.polarity != -1.0) return fail(key + "polarity", "must be +1 or -1");
    if (coil.turns <= 0) return fail(key + "turns", "must be > 0");
    if (!(coil.area_m2 > 0.0)) return fail(key + "area_m2", "must be > 0");
    if (!(coil.resistance_Ohm > 0.0)) return fail(key + "resistance_ohm", "must be > 0");
    if (!(coil.inductance_H >= 0.0)) return fail(key + "inductance_H", "must be >= 0");
    if (!(coil.maxDipole_Am2 >= 0.0)) return fail(key + "max_dipole_Am2", "must be >= 0 (0: no limit)");
    if (!(coil.ratedCurrent_A >= 0.0)) return fail(key + "rated_current_A", "must be >= 0");
    if (!(coil.supplyVoltage_V > 0.0)) return fail(key + "supply_voltage_V", "must be > 0");
    if (coil.kind == CoilKind::Rod && !(coil.rodLength_m > 0.0 && coil.rodDiameter_m > 0.0))
      return fail(key + "rod_length_m", "a rod needs rod_length_m and rod_diameter_m > 0 (eq. 87 mu_t rule)");
  }

  const SensorConfig& sn = s.sensors;
  if (!(sn.magnetometer.noiseSigma_T >= 0.0)) return fail("sensors.magnetometer.noise_sigma_T", "must be >= 0");
  if (!(sn.magnetometer.resolution_T > 0.0)) return fail("sensors.magnetometer.resolution_T", "must be > 0");
  if (!(sn.magnetometer.range_T.minCoeff() > 0.0)) return fail("sensors.magnetometer.range_T", "must be > 0");
  if (!finite(sn.magnetometer.mtqCoupling_T_per_Am2)) return fail("sensors.magnetometer.mtq_coupling_T_per_Am2", "must be finite");
  if (!(sn.gyroscope.arwDensity_radpsPerRtHz >= 0.0)) return fail("sensors.gyroscope.arw_density_rad_s_sqrtHz", "must be >= 0");
  if (!(sn.gyroscope.biasRandomWalk_radps2PerRtHz >= 0.0)) return fail("sensors.gyroscope.bias_random_walk_rad_s2_sqrtHz", "must be >= 0");
  if (!(sn.gyroscope.crossAxisBound >= 0.0 && sn.gyroscope.crossAxisBound < 0.2)) return fail("sensors.gyroscope.cross_axis_bound", "must be in [0, 0.2)");
  if (sn.sunSensor.photodiodesPerPanel < 1 || sn.sunSensor.photodiodesPerPanel > kMaxDiodesPerPanel)
    return fail("sensors.sun.photodiodes_per_panel", "must be 1 or 2");
  if (!(sn.sunSensor.fieldOfViewHalfAngle_rad > 0.0 && sn.sunSensor.fieldOfViewHalfAngle_rad <= 1.5707963267948966))
    return fail("sensors.sun.field_of_view_half_angle_deg", "must be in (0, 90]");
  if (!(sn.sunSensor.radiantArea_m2 > 0.0)) return fail("sensors.sun.radiant_area_mm2", "must be > 0");
  if (!(sn.sunSensor.responsivity_A_W > 0.0)) return fail("sensors.sun.responsivity_A_W", "must be > 0");
  if (!(sn.temperature.lsb_K > 0.0)) return fail("sensors.temperature.lsb_K", "must be > 0");
  if (!(sn.temperature.timeConstant_s > 0.0)) return fail("sensors.temperature.time_constant_s", "must be > 0");
  if (!(sn.gnss.positionSigma_m >= 0.0)) return fail("sensors.gnss.position_sigma_m", "must be >= 0");
  if (!(sn.gnss.velocitySigma_mps >= 0.0)) return fail("sensors.gnss.velocity_sigma_m_s", "must be >= 0");
  for (std::size_t k = 0; k < sn.battery.profile.size(); ++k) {
    const auto& p = sn.battery.profile[k];
    if (!(p[1] >= 0.0 && p[1] <= 1.0)) return fail("sensors.battery.profile", "state of charge must be in [0, 1]");
    if (k > 0 && !(p[0] > sn.battery.profile[k - 1][0])) return fail("sensors.battery.profile", "times must increase");
  }

  if (c.orbit.kind == OrbitConfig::Kind::Circular) {
    if (!(c.orbit.circular.altitude_m > 100e3 && c.orbit.circular.altitude_m < 40000e3))
      return fail("orbit.altitude_km", "must be within 100..40000 km");
    if (!std::isfinite(c.orbit.circular.inclination_rad)) return fail("orbit.inclination_deg", "must be finite");
    if (!(c.orbit.circular.tropicalYear_s > 0.0)) return fail("orbit.tropical_year_s", "must be > 0");
  } else if (c.orbit.tle.line1.empty() || c.orbit.tle.line2.empty()) {
    return fail("orbit.tle", "two TLE lines required");
  }
  if (!(std::abs(c.initial.q_BI.norm() - 1.0) < 1e-6)) return fail("initial.q_BI", "must be a unit quaternion");
  if (!c.initial.omega_BI_B_radps.allFinite()) return fail("initial.omega_BI_B_rad_s", "must be finite");
  if (c.integration.step_ns <= 0) return fail("integration.step_ms", "must be > 0");
  if (c.integration.controlPeriod_ns < c.integration.step_ns) return fail("integration.control_period_ms", "must be >= the step");
  for (std::size_t k = 0; k < c.sensorFaults.size(); ++k) {
    const SensorFault& f = c.sensorFaults[k];
    const std::string key = "faults.sensor[" + std::to_string(k) + "].";
    if (!(f.end_s > f.start_s)) return fail(key + "end_s", "must be after start_s");
    if (!(f.probability >= 0.0 && f.probability <= 1.0)) return fail(key + "probability", "must be in [0, 1]");
    if (f.kind == SensorFaultKind::NoiseScale && !(f.value.x() >= 0.0)) return fail(key + "value", "noise scale must be >= 0");
    if (f.panel < -1 || f.panel >= kSunPanels) return fail(key + "panel", "must be 0..5 (+X,-X,+Y,-Y,+Z,-Z)");
    if (f.panel >= 0 && f.sensor != SensorId::SunSensor) return fail(key + "panel", "only for the sun sensor");
    if (!f.value.allFinite()) return fail(key + "value", "must be finite");
  }
  for (std::size_t k = 0; k < c.actuatorFaults.size(); ++k) {
    const ActuatorFault& f = c.actuatorFaults[k];
    const std::string key = "faults.actuator[" + std::to_string(k) + "].";
    if (f.coil < 0 || static_cast<std::size_t>(f.coil) >= s.actuators.coils.size()) return fail(key + "coil", "no such coil");
    if (!(f.end_s > f.start_s)) return fail(key + "end_s", "must be after start_s");
    if (f.stuckDuty && !(std::abs(*f.stuckDuty) <= 1.0)) return fail(key + "duty", "must be in [-1, 1]");
  }
  return {};
}

}  // namespace adcs::plant
