#pragma once
// Plain configuration data of the plant: what a spacecraft file (config/spacecraft/*.toml) and the plant
// part of a scenario file describe. All quantities SI unless the name carries a unit. The loader lives in
// the separate target adcs_plant_config (adcs/plant/config_loader.hpp); validate() is in adcs_plant.
// docs/plant.md gives the source (seed equation/table) of every default.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adcs/plant/attitude.hpp"

namespace adcs::plant {

// ---------------------------------------------------------------- spacecraft body
struct MassProperties {
  double mass_kg = 1.3;                                          // JNANAM Variables Table
  Eigen::Matrix3d inertia_B_kgm2 = Eigen::Matrix3d::Identity() * 2.1667e-3;  // about the CoM, body axes
};

// A box body. Positions are given relative to a stated reference origin (JNANAM: the corner the Variables
// Table's Cm = [0.05 0.05 0.05] m is measured from; Pegasus: the centre of gravity); the plant works about
// the centre of mass.
struct Geometry {
  Eigen::Vector3d size_m{0.1, 0.1, 0.1};                   // edge lengths along x_B, y_B, z_B
  Eigen::Vector3d geometricCentre_m{0.05, 0.05, 0.05};     // from the reference origin
  Eigen::Vector3d centreOfMass_m{0.05, 0.05, 0.05};        // from the reference origin
  [[nodiscard]] Eigen::Vector3d geometricCentreFromCom_B_m() const { return geometricCentre_m - centreOfMass_m; }
};

// ---------------------------------------------------------------- environment constants
struct EnvironmentConstants {
  double earthRadius_m = 6371200.0;            // JNANAM Variables Table Re (gravity-gradient, altitude)
  double gravitationalConstant = 6.67428e-11;  // JNANAM Variables Table G [m^3 kg^-1 s^-2]
  double earthMass_kg = 5.972e24;              // JNANAM Variables Table M
  double solarFlux_W_m2 = 1361.0;              // Fs of JNANAM eq. 60 (not given there; IAU 2015 nominal)
  double speedOfLight_mps = 299792458.0;       // c of JNANAM eq. 60
  // Exponential atmosphere rho = rho0 exp(-(h - h0)/H): Pegasus table 4.3 rho0 at h0 = 450 km; H is the
  // scale height of the 450-500 km band of the exponential model Pegasus cites ([31], Vallado table 8-4).
  double atmosphereDensity0_kg_m3 = 1.585e-12;
  double atmosphereReferenceAltitude_m = 450.0e3;
  double atmosphereScaleHeight_m = 60.828e3;
  double albedoReflectivity = 0.30;            // mean Earth Bond albedo (substitute for the TOMS data)
  [[nodiscard]] double mu() const { return gravitationalConstant * earthMass_kg; }
};

// ---------------------------------------------------------------- disturbances (parameters)
struct DisturbanceParams {
  double dragCoefficient = 2.0;                // JNANAM eq. 58 (FYS spec), Pegasus table 4.1
  double srpReflectionCoefficient = 0.6;       // q of JNANAM eq. 60
  Eigen::Vector3d residualDipoleConst_B_Am2 = Eigen::Vector3d(0.048, 0.051, 0.047);  // JNANAM eq. 62 / eq. 86
  // m_var of eq. 62: first-order Gauss-Markov per axis, stationary sigma = bound/3 and clamped to the
  // bound |m_const,i|/9 of eq. 63 times this fraction (<= 1).
  double residualDipoleVarFraction = 1.0;
  double residualDipoleVarTimeConstant_s = 600.0;
  double torqueNoisePsd_N2m2_Hz = 1.0e-20;     // Pegasus section 4.1 (tau_eta of eq. 4.9)
  double torqueNoiseSampleTime_s = 0.1;        // Pegasus: band-limited white noise, Ts = 100 ms
};

// ---------------------------------------------------------------- actuators
enum class CoilKind : std::uint8_t { Rod, AirCoil };

struct CoilConfig {
  std::string name;
  CoilKind kind = CoilKind::AirCoil;
  int axis = 0;            // body axis driven: 0 x, 1 y, 2 z; the driver channel of the same index drives it
  double polarity = 1.0;   // +1 or -1: sign of the dipole along +axis for a positive duty
  int turns = 1;           // N of JNANAM eq. 87
  double area_m2 = 0.0;    // A of JNANAM eq. 87
  double rodLength_m = 0.0;    // for the mu_t rule of eq. 87 (rods only)
  double rodDiameter_m = 0.0;
  double resistance_Ohm = 1.0;
  double inductance_H = 0.0;   // 0: the average current follows the duty instantly
  double maxDipole_Am2 = 0.0;  // saturation |m| <= m_max per coil
  double ratedCurrent_A = 0.0; // data-sheet rating; exceeding it is counted, not clipped (docs/plant.md)
  double supplyVoltage_V = 3.3;
};

struct ActuatorConfig {
  std::vector<CoilConfig> coils;
  double pwmFrequency_Hz = 1000.0;
};

// ---------------------------------------------------------------- sensors
struct MagnetometerConfig {
  double noiseSigma_T = 0.6e-6;        // BMX160 table "Output Noise (Regular Preset)" (see docs/plant.md)
  double resolution_T = 0.3e-6;        // BMX160 table "Device Resolution"
  Eigen::Vector3d range_T{1300e-6, 1300e-6, 2500e-6};  // BMX160/BMM150 data sheet (not in the seed)
  double zeroOffsetBound_T = 0.0;      // drawn uniform in +-bound per axis; datasheet +-40 uT (uncalibrated)
  double scaleErrorBound = 0.0;        // drawn uniform, diagonal of A in eq. 71
  double misalignmentBound_rad = 0.0;  // drawn uniform, small-angle off-diagonal part of A in eq. 71
  double sensitivityTempDrift_per_K = 0.0001;  // BMX160 table +-0.01 %/K, drawn sign per axis
  // Field added at the sensor by the energised magnetorquers, per unit of coil dipole: b_S += C * m_B_Am2
  // [T/(A m^2)]. Off by default (no geometry in the seeds); docs/plant.md gives the dipole-field scale.
  Eigen::Matrix3d mtqCoupling_T_per_Am2 = Eigen::Matrix3d::Zero();
};

enum class GyroRange : std::uint8_t { Dps125 = 0, Dps250, Dps500, Dps1000, Dps2000 };
[[nodiscard]] inline double gyroRangeDps(GyroRange r) {
  constexpr std::array<double, 5> kRange{125.0, 250.0, 500.0, 1000.0, 2000.0};
  return kRange.at(static_cast<std::size_t>(r));
}
// The range whose full scale is exactly rangeDps (125, 250, 500, 1000, 2000); empty otherwise.
[[nodiscard]] inline std::optional<GyroRange> gyroRangeFromDps(double rangeDps) {
  for (std::uint8_t k = 0; k < 5; ++k) {
    if (gyroRangeDps(static_cast<GyroRange>(k)) == rangeDps) return static_cast<GyroRange>(k);
  }
  return std::nullopt;
}
// BMX160 table: 262.4 LSB/(deg/s) at +-125 deg/s; halves with each doubling of the range.
[[nodiscard]] inline double gyroLsbPerDps(GyroRange r) { return 262.4 * 125.0 / gyroRangeDps(r); }

struct GyroscopeConfig {
  GyroRange range = GyroRange::Dps125;
  double arwDensity_radpsPerRtHz = 0.007 * 0.017453292519943295;  // sigma_v, BMX160 table 0.007 dps/sqrt(Hz)
  // sigma_u of eq. 75: from the BMX160 "bias stability 3 deg/h" over a 1000 s correlation time
  // (sigma_u = 3 deg/h / sqrt(1000 s)); docs/plant.md.
  double biasRandomWalk_radps2PerRtHz = 3.0 / 3600.0 * 0.017453292519943295 / 31.622776601683793;
  double zeroRateOffsetBound_radps = 3.0 * 0.017453292519943295;  // BMX160 table +-3 deg/s
  double offsetTempDriftBound_radpsPerK = 0.05 * 0.017453292519943295;  // BMX160 table +-0.05 deg/s/K
  double crossAxisBound = 0.02;        // BMX160 table 2 %
  double scaleErrorBound = 0.0;        // not in the seed table
  double sensitivityTempDrift_per_K = 0.0002;  // BMX160 table +-0.02 %/K
};

struct SunSensorConfig {
  int photodiodesPerPanel = 2;         // JNANAM "Coarse Sun Sensor": two diodes, one for redundancy
  double fieldOfViewHalfAngle_rad = 60.0 * 0.017453292519943295;  // sun sensor table +-60 deg
  double radiantArea_m2 = 0.27e-6;     // sun sensor table 0.27 mm^2
  double responsivity_A_W = 0.35;      // broadband silicon responsivity to sunlight (assumption)
  double shotNoiseFraction = 0.01;     // JNANAM eq. 80: (1 +- 0.01 w_k), w ~ Poisson(1)
  [[nodiscard]] double fullSunCurrent_A(double flux_W_m2) const { return flux_W_m2 * radiantArea_m2 * responsivity_A_W; }
};

struct TemperatureConfig {
  double lsb_K = 0.002;                // BMX160 temperature table slope 0.002 K/LSB
  double offsetBound_K = 2.0;          // BMX160 temperature table +-2 K, drawn uniform
  double rawZero_K = 296.15;           // BMX160: raw 0 reads 23 degC
  double sunlitTemperature_K = 303.15; // first-order thermal profile (assumption, docs/plant.md)
  double eclipseTemperature_K = 268.15;
  double timeConstant_s = 1500.0;
  double initial_K = 293.15;
};

struct GnssConfig {
  double positionSigma_m = 1.5;        // NovAtel OEM7700 single-point class (JNANAM "Orbit Propagator")
  double velocitySigma_mps = 0.03;
};

struct BatteryConfig {
  // Piecewise-linear state of charge [0..1] versus time since epoch [s]; held after the last point.
  std::vector<std::array<double, 2>> profile{{0.0, 0.9}};
};

struct SensorConfig {
  MagnetometerConfig magnetometer;
  GyroscopeConfig gyroscope;
  SunSensorConfig sunSensor;
  TemperatureConfig temperature;
  GnssConfig gnss;
  BatteryConfig battery;
};

struct SpacecraftConfig {
  std::string name = "jnanam";
  MassProperties mass;
  Geometry geometry;
  EnvironmentConstants environment;
  DisturbanceParams disturbances;
  ActuatorConfig actuators;
  SensorConfig sensors;
};

// ---------------------------------------------------------------- orbit, epoch, initial state
struct TleOrbit {
  std::string line1;
  std::string line2;
};

// Pegasus section 2.2.1: circular orbit, eq. 2.15 (anomaly and RAAN linear in time), eq. 2.16 period.
struct CircularOrbit {
  double altitude_m = 450.0e3;            // table 4.2
  double inclination_rad = 98.0 * 0.017453292519943295;
  double raan0_rad = 250.0 * 0.017453292519943295;
  double anomaly0_rad = 84.0 * 0.017453292519943295;
  double tropicalYear_s = 31556925.261;   // table 4.3 (RAAN rate of eq. 2.15b)
};

struct OrbitConfig {
  enum class Kind : std::uint8_t { Tle, Circular } kind = Kind::Tle;
  TleOrbit tle;
  CircularOrbit circular;
};

// UTC calendar instant of t = 0.
struct UtcEpoch {
  int year = 2023;
  int month = 7;
  int day = 2;
  int hour = 0;
  int minute = 0;
  double second = 0.0;
};

struct InitialState {
  Quat q_BI = quatIdentity();
  Eigen::Vector3d omega_BI_B_radps = Eigen::Vector3d::Zero();
};

struct IntegrationConfig {
  std::int64_t step_ns = 10'000'000;            // RK4 step (issue 4: default 10 ms)
  std::int64_t controlPeriod_ns = 100'000'000;  // one SYNC period (Pegasus table 4.8 Ts = 100 ms)
};

struct ModelSwitches {
  bool gravityGradient = true;
  bool aerodynamic = true;
  bool solarPressure = true;
  bool residualDipole = true;
  bool torqueNoise = true;
  bool magnetorquers = true;
  bool albedo = true;
  bool eclipse = true;
  bool sensorNoise = true;   // all sensor random errors (noise, drawn offsets); off for exact-value tests
};

// ---------------------------------------------------------------- faults
enum class SensorId : std::uint8_t { Magnetometer, Gyroscope, SunSensor, Temperature, Gnss, Battery };
enum class SensorFaultKind : std::uint8_t { Off, Stuck, Offset, Spike, NoiseScale, Intermittent };

struct SensorFault {
  SensorId sensor = SensorId::Magnetometer;
  SensorFaultKind kind = SensorFaultKind::Off;
  double start_s = 0.0;
  double end_s = 1.0e300;           // active for start_s <= t < end_s
  Eigen::Vector3d value = Eigen::Vector3d::Zero();  // Offset: added (sensor units, SI); Spike: magnitude;
                                                    // NoiseScale: value.x() multiplies the noise sigma
  double probability = 1.0;         // Spike/Intermittent: per sample
  int panel = -1;                   // SunSensor only: panel 0..5 (+X,-X,+Y,-Y,+Z,-Z) or -1 for all
};

enum class ActuatorFaultKind : std::uint8_t { Stuck, Open };
struct ActuatorFault {
  int coil = 0;                     // index into ActuatorConfig::coils
  ActuatorFaultKind kind = ActuatorFaultKind::Open;
  double start_s = 0.0;
  double end_s = 1.0e300;
  std::optional<double> stuckDuty;  // Stuck: duty held; empty = the duty applied just before onset
};

// ---------------------------------------------------------------- the whole plant configuration
struct PlantConfig {
  SpacecraftConfig spacecraft;
  OrbitConfig orbit;
  UtcEpoch epoch;
  InitialState initial;
  IntegrationConfig integration;
  ModelSwitches models;
  std::vector<SensorFault> sensorFaults;
  std::vector<ActuatorFault> actuatorFaults;
  std::uint64_t seed = 1;
};

}  // namespace adcs::plant
