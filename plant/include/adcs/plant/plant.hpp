#pragma once
// adcs::plant::Plant: the truth simulation of one spacecraft (JNANAM or CubeSat Pegasus).
//
// A pure value: no clocks, no logging, no I/O (astro's IGRF coefficients are the only data file). Time is
// integer nanoseconds since the scenario epoch. The same config and seed give bit-identical truth.
//
//   auto plant = adcs::plant::Plant::create(config);          // validates, draws per-unit errors from seed
//   plant->advance(MtqCommand{...});                           // one control period (config.integration)
//   plant->truth().q_BI; plant->sensors().gyroscope.raw; ...
//
// Sensor readings are sampled once at the end of every advance() call (the BMX160, sun sensors, GNSS and
// EPS values the daemon puts on the bus for the next SYNC); reading them consumes no randomness.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <tl/expected.hpp>

#include "adcs/plant/attitude.hpp"
#include "adcs/plant/config.hpp"
#include "adcs/plant/error.hpp"

namespace adcs::plant {

// What the magnetorquer driver receives: signed PWM duty per body axis channel in [-1, 1] (values outside
// are clipped and counted) and one enable bit per channel (bit 0 x, bit 1 y, bit 2 z). A disabled channel
// drives no current whatever its duty.
struct MtqCommand {
  std::array<double, 3> duty{0.0, 0.0, 0.0};
  std::uint8_t enableMask = 0;
};

struct DisturbanceTorques {
  Eigen::Vector3d gravityGradient_B_Nm = Eigen::Vector3d::Zero();   // JNANAM eq. 56 / Pegasus 2.23
  Eigen::Vector3d aerodynamic_B_Nm = Eigen::Vector3d::Zero();       // Pegasus 2.24-2.25, JNANAM eq. 58-59
  Eigen::Vector3d solarPressure_B_Nm = Eigen::Vector3d::Zero();     // JNANAM eq. 60
  Eigen::Vector3d residualDipole_B_Nm = Eigen::Vector3d::Zero();    // JNANAM eq. 61-63
  Eigen::Vector3d noise_B_Nm = Eigen::Vector3d::Zero();             // Pegasus eq. 4.9 tau_eta
  Eigen::Vector3d magnetorquer_B_Nm = Eigen::Vector3d::Zero();      // Pegasus 2.26, m x b
  [[nodiscard]] Eigen::Vector3d disturbanceSum() const {
    return gravityGradient_B_Nm + aerodynamic_B_Nm + solarPressure_B_Nm + residualDipole_B_Nm + noise_B_Nm;
  }
};

// Truth at time t (the end of the last advance()). Torques, dipoles and powers are the values of the last
// integration substep (evaluated at its start).
struct Truth {
  std::int64_t t_ns = 0;                 // since the scenario epoch
  double julianDateUtc = 0.0;            // of t
  Quat q_BI = quatIdentity();            // I = TEME
  Eigen::Vector3d omega_BI_B_radps = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d r_I_m = Eigen::Vector3d::Zero();          // TEME position [m]
  Eigen::Vector3d v_I_mps = Eigen::Vector3d::Zero();          // TEME velocity [m/s]
  Eigen::Vector3d r_E_m = Eigen::Vector3d::Zero();          // ECEF position [m]
  Eigen::Vector3d v_E_mps = Eigen::Vector3d::Zero();          // ECEF velocity [m/s] (relative to ECEF)
  double altitude_m = 0.0;                                // |r| - Re (spherical Earth of the config)
  double atmosphereDensity_kg_m3 = 0.0;
  Eigen::Vector3d magField_I_T = Eigen::Vector3d::Zero();   // IGRF-14 geomagnetic field [T], TEME
  Eigen::Vector3d magField_B_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d sunDir_I = Eigen::Vector3d::UnitX();    // unit vector satellite->Sun, TEME
  Eigen::Vector3d sunDir_B = Eigen::Vector3d::UnitX();
  double sunFraction = 1.0;              // 1 sunlit, 0 umbra, between: penumbra
  double albedoFraction = 0.0;           // albedo irradiance / solar constant, from nadir
  DisturbanceTorques torques;
  Eigen::Vector3d dipole_B_Am2 = Eigen::Vector3d::Zero();     // magnetorquer dipole [A m^2]
  Eigen::Vector3d residualDipole_B_Am2 = Eigen::Vector3d::Zero();
  std::vector<double> coilCurrent_A;     // per configured coil, signed average current
  std::vector<double> coilPower_W;       // per coil, JNANAM eq. 89-90 averaged over the PWM period
  double totalCoilPower_W = 0.0;
  double temperature_K = 293.15;         // board (BMX160) temperature
  double batteryStateOfCharge = 1.0;
  double kineticEnergy_J = 0.0;
  Eigen::Vector3d angularMomentum_I_Nms = Eigen::Vector3d::Zero();  // TEME [N m s]
};

// ---------------------------------------------------------------- sensor readings (bus-ready)
struct MagnetometerReading {
  bool valid = false;
  std::array<std::int16_t, 3> raw{};      // 0.3 uT/LSB (BMX160 resolution), sensor = body axes
  Eigen::Vector3d field_T = Eigen::Vector3d::Zero();  // raw * resolution (what the raw value means)
  std::array<bool, 3> saturated{};
};

struct GyroscopeReading {
  bool valid = false;
  GyroRange range = GyroRange::Dps125;
  double lsbPerDps = 262.4;               // sensitivity of the selected range
  std::array<std::int16_t, 3> raw{};      // rate_dps = raw / lsbPerDps
  Eigen::Vector3d rate_radps = Eigen::Vector3d::Zero();  // raw converted back to rad/s
  std::array<bool, 3> saturated{};
};

struct TemperatureReading {
  bool valid = false;
  std::int16_t raw = 0;                   // 0.002 K/LSB, 0 = 23 degC (BMX160)
  double temperature_K = 0.0;             // raw converted back
};

inline constexpr int kSunPanels = 6;      // order +X, -X, +Y, -Y, +Z, -Z (docs/plant.md maps JNANAM i1..i6)
inline constexpr int kMaxDiodesPerPanel = 2;
struct SunSensorReading {
  std::array<std::array<double, kMaxDiodesPerPanel>, kSunPanels> current_A{};  // photocurrent [A]
  std::array<std::array<bool, kMaxDiodesPerPanel>, kSunPanels> valid{};
  int diodesPerPanel = 2;
};

struct GnssReading {
  bool valid = false;
  Eigen::Vector3d r_E_m = Eigen::Vector3d::Zero();   // ECEF position with noise [m]
  Eigen::Vector3d v_E_mps = Eigen::Vector3d::Zero();   // ECEF velocity with noise [m/s]
};

struct BatteryReading {
  bool valid = false;
  double stateOfCharge = 0.0;            // 0..1
};

struct SensorReadings {
  std::int64_t t_ns = 0;                 // sample instant
  MagnetometerReading magnetometer;
  GyroscopeReading gyroscope;
  TemperatureReading temperature;
  SunSensorReading sunSensor;
  GnssReading gnss;
  BatteryReading battery;
};

// Counters of things the plant clipped or noticed (never silent).
struct PlantCounters {
  std::uint64_t dutyClipped = 0;         // |duty| > 1 commands
  std::uint64_t coilOverRated = 0;       // substeps with |I| > rated current on some coil
  std::uint64_t coilSaturated = 0;       // substeps with |m| clipped at m_max on some coil
  std::uint64_t nonFiniteCommand = 0;    // NaN/inf duties (treated as 0)
  std::uint64_t environmentFailures = 0; // ephemeris failures (e.g. SGP4 decay): last good sample held
};

class PlantImpl;

// Orbit + environment source. The default (astro-backed) one is made by Plant::create; tests may inject
// their own through the second constructor.
struct EnvironmentSample {
  Eigen::Vector3d r_I_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_I_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d magField_I_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d sunDir_I = Eigen::Vector3d::UnitX();
  double sunFraction = 1.0;
  Eigen::Matrix3d dcm_EI = Eigen::Matrix3d::Identity();   // TEME -> ECEF
  bool ok = true;                                          // false: the models failed at t (e.g. decay)
};

class Ephemeris {
 public:
  virtual ~Ephemeris() = default;
  // Environment at t_ns since the epoch. Must be deterministic and side-effect free.
  [[nodiscard]] virtual EnvironmentSample at(std::int64_t t_ns) const = 0;
};

// Validates a configuration (every numeric range, coil indices, fault entries). The error names the
// TOML key the value comes from.
[[nodiscard]] tl::expected<void, ConfigError> validate(const PlantConfig& config);

class Plant {
 public:
  // Validates, builds the astro-backed ephemeris (SGP4 or circular orbit, IGRF-14, sun, eclipse) and draws
  // the per-unit sensor errors from config.seed.
  [[nodiscard]] static tl::expected<Plant, ConfigError> create(const PlantConfig& config);
  // Same with a caller-supplied ephemeris (tests, replay).
  [[nodiscard]] static tl::expected<Plant, ConfigError> create(const PlantConfig& config,
                                                               std::shared_ptr<const Ephemeris> ephemeris);

  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;
  Plant(const Plant&);             // deep copy: a copy continues bit-identically
  Plant& operator=(const Plant&);
  ~Plant();

  // Integrates dt_ns (> 0) with the command held, in RK4 substeps of config.integration.step_ns (the last
  // one shorter if needed), then samples the sensors at the new time.
  void advance(std::int64_t dt_ns, const MtqCommand& command);
  // One control period (config.integration.controlPeriod_ns).
  void advance(const MtqCommand& command);

  // Gyroscope range as selected over the bus (BMX160 GYR_RANGE); effective from the next sample.
  void setGyroRange(GyroRange range);

  [[nodiscard]] const Truth& truth() const;
  [[nodiscard]] const SensorReadings& sensors() const;
  [[nodiscard]] const PlantCounters& counters() const;
  [[nodiscard]] const PlantConfig& config() const;

 private:
  explicit Plant(std::unique_ptr<PlantImpl> impl);
  std::unique_ptr<PlantImpl> impl_;
};

}  // namespace adcs::plant
