#pragma once
// Message structs of the adcs-hil ICD in SI units (docs/icd.md "Messages"). The wire form (scaled
// little-endian integers, fixed DLC) lives only in codec.cpp; these structs never carry raw counts.
//
// Conventions (ARCHITECTURE.md "Naming"): q_BI rotates I->B, x_B = q_BI * x_I, Hamilton product, scalar
// first on the wire; I = ECI/TEME; E = ECEF; S = sensor frame (the BMX160 axes are aligned with B,
// JNANAM "Sensors placement", so S == B for this ICD); SI units everywhere.
#include <array>
#include <cstdint>
#include <optional>

#include "adcs/protocol/ids.hpp"

namespace adcs::protocol {

// ---------------------------------------------------------------- common fields
// SYNC counter: CiA 301 synchronous counter, 1..kSyncCounterMax, wraps to 1 (0 and >240 are reserved).
inline constexpr std::uint8_t kSyncCounterMax = 240;

// Status nibble carried in every sensor frame (low 4 bits of the status byte; upper bits reserved = 0
// unless the message defines them).
struct SensorStatus {
  bool valid = false;           // bit 0: measurement usable
  bool saturated = false;       // bit 1: at least one axis clipped at the range limit
  bool stale = false;           // bit 2: no new sample since the previous SYNC
  bool selfTestFailed = false;  // bit 3
  friend bool operator==(const SensorStatus&, const SensorStatus&) = default;
};

// ---------------------------------------------------------------- network management
enum class NmtCommandSpecifier : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};
struct NmtCommand {  // COB 0x000, DLC 2
  NmtCommandSpecifier command = NmtCommandSpecifier::Start;
  std::uint8_t targetNode = 0;  // 0 = all nodes, else a node ID of this ICD
  friend bool operator==(const NmtCommand&, const NmtCommand&) = default;
};

struct Sync {  // COB 0x080, DLC 1
  std::uint8_t counter = 1;  // 1..240
  friend bool operator==(const Sync&, const Sync&) = default;
};

// CiA 301 TIME_OF_DAY (COB 0x100, DLC 6): ms after midnight (28 bits) + days since 1984-01-01.
struct TimeOfDay {
  std::uint32_t msAfterMidnight = 0;  // 0..86'399'999 (a leap second 86'400'000..86'400'999 is accepted)
  std::uint16_t daysSince1984 = 0;
  friend bool operator==(const TimeOfDay&, const TimeOfDay&) = default;
};
// UTC nanoseconds since 1970-01-01 (POSIX, no leap seconds) <-> TIME_OF_DAY (truncates to the ms).
TimeOfDay timeOfDayFromUnix_ns(std::int64_t unixTime_ns);
std::int64_t unixNsFromTimeOfDay(const TimeOfDay& t);

enum class NmtState : std::uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};
struct Heartbeat {  // COB 0x700 + node, DLC 1, 1 Hz
  NodeId node = NodeId::Adcs;
  NmtState state = NmtState::BootUp;
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

// CiA 301 emergency error codes (Table "Emergency error codes") used in this ICD.
namespace emcy {
inline constexpr std::uint16_t kErrorReset = 0x0000;
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kCurrent = 0x2000;
inline constexpr std::uint16_t kVoltage = 0x3000;
inline constexpr std::uint16_t kTemperature = 0x4000;
inline constexpr std::uint16_t kDeviceHardware = 0x5000;
inline constexpr std::uint16_t kDeviceSoftware = 0x6000;
inline constexpr std::uint16_t kAdditionalModules = 0x7000;
inline constexpr std::uint16_t kMonitoring = 0x8000;
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;
inline constexpr std::uint16_t kHeartbeatError = 0x8130;
inline constexpr std::uint16_t kCanRecoveredBusOff = 0x8140;
inline constexpr std::uint16_t kProtocolError = 0x8200;
inline constexpr std::uint16_t kPdoLengthError = 0x8210;
inline constexpr std::uint16_t kPdoLengthExceeded = 0x8220;
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kExternal = 0x9000;
inline constexpr std::uint16_t kDeviceSpecific = 0xFF00;
// Error register (OD 0x1001) bits.
inline constexpr std::uint8_t kRegGeneric = 0x01;
inline constexpr std::uint8_t kRegCurrent = 0x02;
inline constexpr std::uint8_t kRegVoltage = 0x04;
inline constexpr std::uint8_t kRegTemperature = 0x08;
inline constexpr std::uint8_t kRegCommunication = 0x10;
inline constexpr std::uint8_t kRegDeviceProfile = 0x20;
inline constexpr std::uint8_t kRegManufacturer = 0x80;  // bit 6 is reserved (always 0)
}  // namespace emcy

struct Emergency {  // COB 0x080 + node, DLC 8
  NodeId node = NodeId::Adcs;
  std::uint16_t errorCode = emcy::kErrorReset;
  std::uint8_t errorRegister = 0;  // bit 6 reserved
  std::array<std::uint8_t, 5> manufacturer{};  // ADCS: [0] = AdcsFault code (docs/icd.md), rest 0
  friend bool operator==(const Emergency&, const Emergency&) = default;
};

// ---------------------------------------------------------------- BMX160 node (10 Hz)
// BMX160 magnetometer: wire int16 counts at 0.3 uT/LSB (JNANAM "Magnetometers", device resolution
// 0.3 uT), range +-9830.1 uT, -32768 reserved.
struct MagnetometerSample {  // COB 0x191, DLC 8
  std::array<double, 3> magField_S_T{};  // T
  SensorStatus status;
  std::uint8_t syncCounter = 1;  // SYNC this sample belongs to
  friend bool operator==(const MagnetometerSample&, const MagnetometerSample&) = default;
};

// BMX160 GYR_RANGE register code; sensitivity 16.4 * 2^code LSB/(deg/s) (JNANAM "Gyroscope": 262.4 at
// +-125 deg/s). The standby->detumbling trigger 2.72 rad/s = 155.8 deg/s (JNANAM "Triggers") needs at
// least +-250 deg/s, hence the range travels in every gyro frame.
enum class GyroRange : std::uint8_t { Dps2000 = 0, Dps1000 = 1, Dps500 = 2, Dps250 = 3, Dps125 = 4 };
double gyroSensitivity_LsbPerDps(GyroRange r);  // 16.4 .. 262.4
double gyroFullScale_radps(GyroRange r);        // 32767 counts in rad/s
GyroRange smallestGyroRangeFor(double maxRate_radps);  // finest range whose full scale covers the rate

struct GyroSample {  // COB 0x291, DLC 8
  std::array<double, 3> omega_S_radps{};  // rad/s (sensor frame == body frame, uncorrected for bias)
  GyroRange range = GyroRange::Dps125;
  SensorStatus status;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const GyroSample&, const GyroSample&) = default;
};

// BMX160 temperature: 0.002 K/LSB (JNANAM "Temperature sensor"), 0 counts = 23 degC (BMX160
// datasheet register 0x20-0x21), range 230.6..361.7 K i.e. covers -40..85 degC; -32768 reserved (invalid).
struct ImuTemperature {  // COB 0x391, DLC 4
  double temperature_K = 296.15;
  SensorStatus status;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const ImuTemperature&, const ImuTemperature&) = default;
};

// ---------------------------------------------------------------- sun-sensor/EPS node
// Six panels (+X, -X, +Y, -Y, +Z, -Z), two photodiodes each (JNANAM "Coarse Sun Sensor": "two
// photodiodes ... one for redundancy"): 12 currents, all on the bus. Photodiode p = 2*panel + k,
// k = 0 primary, 1 redundant. Wire: 12-bit unsigned, 0.125 uA/LSB, 0..511.75 uA; 0xFFF = not available.
inline constexpr int kPanelCount = 6;
inline constexpr int kPhotodiodeCount = 12;
inline constexpr int kPhotodiodesPerGroup = 4;
inline constexpr int kSunSensorGroups = 3;
enum class Panel : std::uint8_t { PlusX = 0, MinusX = 1, PlusY = 2, MinusY = 3, PlusZ = 4, MinusZ = 5 };
constexpr int photodiodeIndex(Panel p, int redundant) { return 2 * static_cast<int>(p) + (redundant ? 1 : 0); }

struct SunSensorGroup {  // COB 0x192/0x292/0x392 for group 0/1/2, DLC 8
  std::uint8_t group = 0;  // 0..2: photodiodes 4*group .. 4*group+3
  std::array<std::optional<double>, 4> current{};  // A; nullopt = not available (0xFFF)
  SensorStatus status;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const SunSensorGroup&, const SunSensorGroup&) = default;
};
// The 12 photodiodes of one cycle; split into / assembled from the three group frames.
struct SunSensorSample {
  std::array<std::optional<double>, kPhotodiodeCount> current{};  // A, index photodiodeIndex()
  SensorStatus status;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const SunSensorSample&, const SunSensorSample&) = default;
};
std::array<SunSensorGroup, kSunSensorGroups> splitSunSensor(const SunSensorSample& s);

struct BatteryFlags {
  bool valid = false;     // bit 0
  bool charging = false;  // bit 1
  bool low = false;       // bit 2: below the EPS low-voltage limit (safe-mode trigger is the ADCS OD 0x2120 sub 4)
  friend bool operator==(const BatteryFlags&, const BatteryFlags&) = default;
};
struct BatteryState {  // COB 0x492, DLC 8, 1 Hz
  double voltage_V = 0.0;        // uint16, 1 mV/LSB, 0..65.534 V (0xFFFF reserved)
  double current_A = 0.0;        // int16, 1 mA/LSB, +-32.767 A, > 0 charging (-32768 reserved)
  double stateOfCharge = 0.0;    // uint8, 0.5 %/LSB, 0..1 (raw 0..200; 201..255 reserved)
  double temperature_K = 293.15; // int8, 1 K/LSB, offset 273.15 K (-128 reserved)
  BatteryFlags flags;
  std::uint8_t syncCounter = 1;  // latest SYNC at sampling
  friend bool operator==(const BatteryState&, const BatteryState&) = default;
};

// ---------------------------------------------------------------- GNSS receiver (1 Hz)
enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };
// One ECEF axis of a fix: int32 position at 1 cm/LSB (+-21474 km), int24 velocity at 1 mm/s/LSB
// (+-8388 m/s), status byte: bit 0 fix valid, bits 4..7 fix sequence (the three axis frames of one fix
// share it), bits 1..3 reserved.
struct GnssAxisState {  // COB 0x194/0x294/0x394 for X/Y/Z, DLC 8
  Axis axis = Axis::X;
  double position_m = 0.0;    // r_E_m component
  double velocity_mps = 0.0;  // v_E_mps component (ECEF-relative velocity)
  bool fixValid = false;
  std::uint8_t fixSequence = 0;  // 0..15
  friend bool operator==(const GnssAxisState&, const GnssAxisState&) = default;
};
struct GnssFix {
  std::array<double, 3> r_E_m{};  // m
  std::array<double, 3> v_E_mps{};  // m/s
  bool fixValid = false;
  std::uint8_t fixSequence = 0;  // 0..15
  friend bool operator==(const GnssFix&, const GnssFix&) = default;
};
std::array<GnssAxisState, 3> splitGnssFix(const GnssFix& fix);

// ---------------------------------------------------------------- magnetorquer driver
// Command from the ADCS, answering SYNC k. Duty: int16, 1e-4/LSB, -1..+1 (raw +-10000; beyond = out of
// range); sign = current direction, i.e. sign of the commanded dipole along the axis.
struct MtqCommand {  // COB 0x213, DLC 8
  std::array<double, 3> duty{};  // signed PWM duty cycle per body axis, -1..1
  std::array<bool, 3> enabled{};
  std::uint8_t syncCounter = 1;  // the SYNC this command answers
  friend bool operator==(const MtqCommand&, const MtqCommand&) = default;
};
struct MtqFaultFlags {
  bool overcurrent = false;  // bit 0
  bool openCoil = false;     // bit 1
  bool driverFault = false;  // bit 2
  bool commandTimeout = false;  // bit 3: no valid command for the last cycle, outputs forced off
  friend bool operator==(const MtqFaultFlags&, const MtqFaultFlags&) = default;
};
struct MtqStatus {  // COB 0x193, DLC 8, 1 Hz
  std::array<double, 3> coilCurrent_A{};  // int16, 20 uA/LSB, +-655.34 mA
  MtqFaultFlags faults;
  std::uint8_t syncCounter = 1;  // SYNC of the last command applied
  friend bool operator==(const MtqStatus&, const MtqStatus&) = default;
};

// ---------------------------------------------------------------- ADCS telemetry (10 Hz + 1 Hz)
// JNANAM modes: stand-by, detumbling, nominal, safe (JNANAM "ADCS modes" / "Triggers").
enum class AdcsMode : std::uint8_t { Standby = 0, Detumbling = 1, Nominal = 2, Safe = 3 };

// Estimated q_BI, scalar first, int16 at 1/32767 per LSB (~0.0035 deg per component step). The frame
// has no room for a SYNC counter: it belongs to the cycle of the AdcsRateEstimate frame that follows it
// (both are sent after SYNC k, 0x190 first by arbitration; docs/icd.md "Cycle association").
struct AdcsAttitudeEstimate {  // COB 0x190, DLC 8
  std::array<double, 4> q_BI{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  friend bool operator==(const AdcsAttitudeEstimate&, const AdcsAttitudeEstimate&) = default;
};
struct AdcsRateEstimate {  // COB 0x290, DLC 8
  std::array<double, 3> omega_BI_B_radps{};  // rad/s, int16 1e-4 rad/s/LSB (+-3.2767 rad/s)
  AdcsMode mode = AdcsMode::Standby;   // byte 6 bits 0..2 (4..7 reserved)
  bool eclipse = false;                // byte 6 bit 3
  bool estimateValid = false;          // byte 6 bit 4: q_BI / omega / bias come from a converged estimator
  bool controlActive = false;          // byte 6 bit 5: magnetorquers commanded this cycle
  std::uint8_t syncCounter = 1;
  friend bool operator==(const AdcsRateEstimate&, const AdcsRateEstimate&) = default;
};
struct SensorValidity {  // what the ADCS accepted this cycle
  bool magnetometer = false;  // bit 0
  bool gyroscope = false;     // bit 1
  bool sunSensor = false;     // bit 2
  bool gnss = false;          // bit 3
  bool imuTemperature = false;  // bit 4
  bool battery = false;       // bit 5
  friend bool operator==(const SensorValidity&, const SensorValidity&) = default;
};
struct AdcsGyroBias {  // COB 0x390, DLC 8
  std::array<double, 3> gyroBias_B_radps{};  // rad/s, int16 2e-6 rad/s/LSB (+-0.065534 rad/s = +-3.75 deg/s)
  SensorValidity sensorValidity;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const AdcsGyroBias&, const AdcsGyroBias&) = default;
};
// Attitude (performance) error as the ADCS computes it: rotation vector of q_err = q_BR (estimated body
// w.r.t. the commanded reference), components in B, rad; int16 1e-4 rad/LSB (+-3.2767 rad).
struct AdcsAttitudeError {  // COB 0x490, DLC 8
  std::array<double, 3> attitudeError_B_rad{};  // rad
  bool referenceValid = false;    // byte 6 bit 0: a reference attitude is defined (nominal mode)
  bool torqueSaturated = false;   // byte 6 bit 1: dipole allocation scaled down (JNANAM eq. 49)
  std::uint8_t syncCounter = 1;
  friend bool operator==(const AdcsAttitudeError&, const AdcsAttitudeError&) = default;
};
// Fault counters, uint8 each, wrapping modulo 256 (the full 32-bit counters are in OD 0x2210).
struct AdcsFaultCounters {  // COB 0x1D0 (TPDO5), DLC 8, 1 Hz
  std::uint8_t missedDeadlines = 0;
  std::uint8_t staleSensorFrames = 0;
  std::uint8_t syncErrors = 0;        // repeated / skipped / invalid SYNC counters
  std::uint8_t invalidMeasurements = 0;
  std::uint8_t estimatorResets = 0;
  std::uint8_t canErrors = 0;
  std::uint8_t sdoAborts = 0;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const AdcsFaultCounters&, const AdcsFaultCounters&) = default;
};

// The residual magnetic dipole m_res that the ADCS's eq. 86 compensation subtracts (JNANAM "Residual
// Magnetic Torque"), body frame: the online estimate (flight/core residual_dipole.hpp) when
// estimateActive, else the configured m_hat (flight parameter actuator.residualDipole). Sent every
// 10th SYNC (1 Hz) whether or not estimation is enabled; the flags say which it is.
inline constexpr double kResidualDipoleSigmaMax_Am2 = 63 * 1e-4;  // the 6-bit sigma field's top code
struct AdcsResidualDipole {  // COB 0x3D0 (TPDO7), DLC 8, 1 Hz
  std::array<double, 3> dipole_B_Am2{};  // int16, 2e-5 A m^2/LSB (+-0.65534 A m^2; -32768 reserved)
  bool estimationEnabled = false;        // byte 6 bit 0: flight parameter actuator.residualEstimation = 1
  bool estimateActive = false;           // byte 6 bit 1: the estimator runs and eq. 86 uses its estimate
  // byte 6 bits 2..7: the largest per-axis 1-sigma of the estimate, uint6 at 1e-4 A m^2/LSB, 0..0.0063;
  // the top code 63 (kResidualDipoleSigmaMax_Am2) means ">= 0.0063 A m^2 or no estimate" (NaN encodes as 63).
  double sigma_Am2 = kResidualDipoleSigmaMax_Am2;
  std::uint8_t syncCounter = 1;
  friend bool operator==(const AdcsResidualDipole&, const AdcsResidualDipole&) = default;
};

// ---------------------------------------------------------------- SDO (payload decoded by sdo.hpp)
struct SdoRequest {  // COB 0x600 + server node, DLC 8 (client -> server)
  NodeId server = NodeId::Adcs;
  std::array<std::uint8_t, 8> payload{};
  friend bool operator==(const SdoRequest&, const SdoRequest&) = default;
};
struct SdoResponse {  // COB 0x580 + server node, DLC 8 (server -> client)
  NodeId server = NodeId::Adcs;
  std::array<std::uint8_t, 8> payload{};
  friend bool operator==(const SdoResponse&, const SdoResponse&) = default;
};

}  // namespace adcs::protocol
