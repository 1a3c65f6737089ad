#pragma once
// Node IDs and COB-IDs of the adcs-hil ICD (docs/icd.md "Nodes" and "COB-ID map").
//
// Layout: CANopen CiA 301 predefined connection set (COB-ID = function code + node ID, 11-bit, classic
// CAN 2.0A), as ECSS-E-ST-50-15C tailors it for spacecraft buses and OreSat flies it. All node IDs are
// <= 0x3F so that the extra TPDOs 5..8 can use function code + 0x40 + node ID without colliding with
// any predefined COB-ID of another node (CiA 301 lets every PDO COB-ID be configured; this is our fixed
// configuration, see docs/icd.md).
#include <cstdint>
#include <optional>
#include <string_view>

namespace adcs::protocol {

// CANopen node IDs (1..127; all of ours <= 0x3F).
enum class NodeId : std::uint8_t {
  Obc = 0x01,     // on-board computer: NMT master, SYNC and TIME producer, SDO client (played by the plant/bench)
  Adcs = 0x10,    // the ADCS board = adcs-fsw: SDO server, telemetry TPDOs, magnetorquer command
  Bmx160 = 0x11,  // BMX160 sensor node: magnetometer, gyroscope, temperature
  SunEps = 0x12,  // coarse-sun-sensor photodiodes of the six panels + EPS battery state
  Mtq = 0x13,     // magnetorquer driver (receives the PWM command RPDO)
  Gnss = 0x14,    // GNSS receiver: ECEF position/velocity
};

inline constexpr NodeId kAllNodes[] = {NodeId::Obc, NodeId::Adcs, NodeId::Bmx160,
                                       NodeId::SunEps, NodeId::Mtq, NodeId::Gnss};

constexpr std::uint8_t toRaw(NodeId n) { return static_cast<std::uint8_t>(n); }
std::optional<NodeId> nodeIdFromRaw(std::uint8_t raw);  // nullopt for IDs not in this ICD
std::string_view nodeName(NodeId n);                     // "obc", "adcs", "bmx160", "sun_eps", "mtq", "gnss"

// CiA 301 function codes (upper 4 bits of the 11-bit COB-ID).
namespace fc {
inline constexpr std::uint32_t kNmt = 0x000;
inline constexpr std::uint32_t kSync = 0x080;
inline constexpr std::uint32_t kEmcy = 0x080;  // + node ID (1..127); 0x080 itself is SYNC
inline constexpr std::uint32_t kTime = 0x100;
inline constexpr std::uint32_t kTpdo1 = 0x180;
inline constexpr std::uint32_t kRpdo1 = 0x200;
inline constexpr std::uint32_t kTpdo2 = 0x280;
inline constexpr std::uint32_t kRpdo2 = 0x300;
inline constexpr std::uint32_t kTpdo3 = 0x380;
inline constexpr std::uint32_t kRpdo3 = 0x400;
inline constexpr std::uint32_t kTpdo4 = 0x480;
inline constexpr std::uint32_t kRpdo4 = 0x500;
inline constexpr std::uint32_t kSdoTx = 0x580;  // server -> client (response)
inline constexpr std::uint32_t kSdoRx = 0x600;  // client -> server (request)
inline constexpr std::uint32_t kHeartbeat = 0x700;
inline constexpr std::uint32_t kExtraPdoOffset = 0x40;  // TPDO5..8 = TPDO1..4 base + 0x40 + node ID
}  // namespace fc

constexpr std::uint32_t cobId(std::uint32_t functionCode, NodeId n) { return functionCode + toRaw(n); }

// Every COB-ID this ICD uses (docs/icd.md "COB-ID map"). Anything else decodes as DecodeErrc::UnknownId.
namespace cob {
inline constexpr std::uint32_t kNmt = fc::kNmt;   // OBC -> all, 2 bytes
inline constexpr std::uint32_t kSync = fc::kSync;  // OBC -> all, 1 byte counter, 10 Hz
inline constexpr std::uint32_t kTime = fc::kTime;  // OBC -> all, 6 bytes TIME_OF_DAY, 1 Hz

// BMX160 node (0x11), 10 Hz, synchronous (sent after every SYNC).
inline constexpr std::uint32_t kMagnetometer = cobId(fc::kTpdo1, NodeId::Bmx160);     // 0x191
inline constexpr std::uint32_t kGyroscope = cobId(fc::kTpdo2, NodeId::Bmx160);        // 0x291
inline constexpr std::uint32_t kImuTemperature = cobId(fc::kTpdo3, NodeId::Bmx160);   // 0x391
// Sun-sensor/EPS node (0x12): three photodiode groups at 10 Hz, battery at 1 Hz.
inline constexpr std::uint32_t kSunSensorGroup0 = cobId(fc::kTpdo1, NodeId::SunEps);  // 0x192
inline constexpr std::uint32_t kSunSensorGroup1 = cobId(fc::kTpdo2, NodeId::SunEps);  // 0x292
inline constexpr std::uint32_t kSunSensorGroup2 = cobId(fc::kTpdo3, NodeId::SunEps);  // 0x392
inline constexpr std::uint32_t kBattery = cobId(fc::kTpdo4, NodeId::SunEps);          // 0x492
// Magnetorquer driver (0x13): command from the ADCS (its RPDO1) at 10 Hz, status at 1 Hz.
inline constexpr std::uint32_t kMtqCommand = cobId(fc::kRpdo1, NodeId::Mtq);          // 0x213
inline constexpr std::uint32_t kMtqStatus = cobId(fc::kTpdo1, NodeId::Mtq);           // 0x193
// GNSS receiver (0x14): one frame per ECEF axis, 1 Hz.
inline constexpr std::uint32_t kGnssX = cobId(fc::kTpdo1, NodeId::Gnss);              // 0x194
inline constexpr std::uint32_t kGnssY = cobId(fc::kTpdo2, NodeId::Gnss);              // 0x294
inline constexpr std::uint32_t kGnssZ = cobId(fc::kTpdo3, NodeId::Gnss);              // 0x394
// ADCS (0x10) telemetry: 10 Hz synchronous, fault counters at 1 Hz on TPDO5, residual dipole at 1 Hz on TPDO7.
inline constexpr std::uint32_t kAdcsAttitude = cobId(fc::kTpdo1, NodeId::Adcs);       // 0x190
inline constexpr std::uint32_t kAdcsRate = cobId(fc::kTpdo2, NodeId::Adcs);           // 0x290
inline constexpr std::uint32_t kAdcsGyroBias = cobId(fc::kTpdo3, NodeId::Adcs);       // 0x390
inline constexpr std::uint32_t kAdcsAttitudeError = cobId(fc::kTpdo4, NodeId::Adcs);  // 0x490
inline constexpr std::uint32_t kAdcsFaultCounters =
    cobId(fc::kTpdo1 + fc::kExtraPdoOffset, NodeId::Adcs);                            // 0x1D0
// The residual magnetic dipole eq. 86 compensates (online estimate and its status), 1 Hz on TPDO7
// (TPDO3 base + 0x40 + node ID; TPDO6 is the magnetorquer command 0x213).
inline constexpr std::uint32_t kAdcsResidualDipole =
    cobId(fc::kTpdo3 + fc::kExtraPdoOffset, NodeId::Adcs);                            // 0x3D0
// SDO of the ADCS object dictionary (the only SDO server in this ICD).
inline constexpr std::uint32_t kAdcsSdoRequest = cobId(fc::kSdoRx, NodeId::Adcs);     // 0x610
inline constexpr std::uint32_t kAdcsSdoResponse = cobId(fc::kSdoTx, NodeId::Adcs);    // 0x590
}  // namespace cob

constexpr std::uint32_t emcyCobId(NodeId n) { return cobId(fc::kEmcy, n); }
constexpr std::uint32_t heartbeatCobId(NodeId n) { return cobId(fc::kHeartbeat, n); }

// Rates of the schedule (docs/icd.md "Schedule").
inline constexpr std::int64_t kControlPeriod_ns = 100'000'000;   // 10 Hz, JNANAM "Sampling frequency" 10 Hz
inline constexpr std::int64_t kSlowPeriod_ns = 1'000'000'000;    // 1 Hz: TIME, heartbeat, GNSS, battery
inline constexpr std::uint16_t kHeartbeatPeriod_ms = 1000;       // producer heartbeat time (OD 0x1017)

}  // namespace adcs::protocol
