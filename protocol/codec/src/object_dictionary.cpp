// The ADCS object dictionary table (docs/icd.md "Object dictionary") and the value checks the SDO
// server applies before an OdHandler sees a write. Defaults and ranges cite JNANAM where it gives them.
#include "adcs/protocol/object_dictionary.hpp"

#include <cmath>
#include <limits>
#include <string_view>

#include "adcs/protocol/tle_validator.hpp"

namespace adcs::protocol {
namespace {

using T = OdType;
using A = OdAccess;
constexpr std::int64_t kU32Max = 0xFFFF'FFFF;
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();

// Sorted by (index, subindex). Const entries are answered by the server from minRaw (== maxRaw).
constexpr OdEntry kAdcsOd[] = {
    {0x1000, 0, "deviceType", T::U32, A::Const, 0, 0, 1, "-", 0, OdValidator::None, "CiA 301 device type: no standard profile"},
    {0x1001, 0, "errorRegister", T::U8, A::ReadOnly, 0, 0xBF, 1, "-", 0, OdValidator::None, "CiA 301 error register (bit 6 reserved)"},
    {0x1003, 0, "preDefinedErrorFieldHighestSub", T::U8, A::ReadWrite, 0, 8, 1, "-", 0, OdValidator::None, "CiA 301 error history: number of errors recorded (0..8); write 0 clears it, any other value is refused (0x06090030)"},
    {0x1003, 1, "errorHistory1", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "newest EMCY: bits 0..15 error code, 16..23 ADCS fault code (EMCY byte 3); 0 = none"},
    {0x1003, 2, "errorHistory2", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "the EMCY before, same coding"},
    {0x1003, 3, "errorHistory3", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "older EMCY, same coding"},
    {0x1003, 4, "errorHistory4", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "older EMCY, same coding"},
    {0x1003, 5, "errorHistory5", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "older EMCY, same coding"},
    {0x1003, 6, "errorHistory6", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "older EMCY, same coding"},
    {0x1003, 7, "errorHistory7", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "older EMCY, same coding"},
    {0x1003, 8, "errorHistory8", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "oldest EMCY kept, same coding"},
    {0x1005, 0, "cobIdSync", T::U32, A::ReadOnly, 0x80, 0x80, 1, "-", 0, OdValidator::None, "CiA 301 COB-ID SYNC: 0x080, consumer (bit 30 = 0); fixed in this ICD (ro)", 0x80},
    {0x1006, 0, "communicationCyclePeriod", T::U32, A::ReadOnly, 100000, 100000, 1e-6, "s", 0, OdValidator::None, "CiA 301 communication cycle period: 100 ms (JNANAM 'Sampling frequency' 10 Hz), the period the SYNC watchdog counts in; fixed (ro)", 100000},
    {0x1008, 0, "manufacturerDeviceName", T::VisibleString, A::Const, 0, 0, 1, "-", 8, OdValidator::None, "CiA 301 device name", 0, "adcs-fsw"},
    {0x1009, 0, "manufacturerHardwareVersion", T::VisibleString, A::Const, 0, 0, 1, "-", 8, OdValidator::None, "CiA 301 hardware version (the HIL bench's emulated board)", 0, "hil-1"},
    {0x100A, 0, "manufacturerSoftwareVersion", T::VisibleString, A::Const, 0, 0, 1, "-", 8, OdValidator::None, "CiA 301 software version", 0, "1.15"},
    {0x1014, 0, "cobIdEmcy", T::U32, A::ReadOnly, 0x90, 0x90, 1, "-", 0, OdValidator::None, "CiA 301 COB-ID EMCY: 0x080 + node ID; fixed (ro)", 0x90},
    {0x1016, 0, "consumerHeartbeatTimeHighestSub", T::U8, A::Const, 5, 5, 1, "-", 0, OdValidator::None, "highest sub-index of 0x1016"},
    {0x1016, 1, "consumerHeartbeatBmx160", T::U32, A::ReadWrite, 0, 0x7F'FFFF, 1, "-", 0, OdValidator::None, "CiA 301 consumer heartbeat time: bits 16..22 node ID, 0..15 time in ms (0 = not monitored); BMX160, 3000 ms", 0x11'0BB8},
    {0x1016, 2, "consumerHeartbeatSunEps", T::U32, A::ReadWrite, 0, 0x7F'FFFF, 1, "-", 0, OdValidator::None, "sun-sensor/EPS node, 3000 ms", 0x12'0BB8},
    {0x1016, 3, "consumerHeartbeatMtq", T::U32, A::ReadWrite, 0, 0x7F'FFFF, 1, "-", 0, OdValidator::None, "magnetorquer driver, 3000 ms", 0x13'0BB8},
    {0x1016, 4, "consumerHeartbeatGnss", T::U32, A::ReadWrite, 0, 0x7F'FFFF, 1, "-", 0, OdValidator::None, "GNSS receiver, 3000 ms", 0x14'0BB8},
    {0x1016, 5, "consumerHeartbeatObc", T::U32, A::ReadWrite, 0, 0x7F'FFFF, 1, "-", 0, OdValidator::None, "OBC, 3000 ms", 0x01'0BB8},
    {0x1017, 0, "producerHeartbeatTime", T::U16, A::ReadWrite, 0, 65535, 1e-3, "s", 0, OdValidator::None, "heartbeat period, 1000 ms default, 0 = off; own timer in every NMT state", 1000},
    {0x1018, 0, "identityHighestSub", T::U8, A::Const, 4, 4, 1, "-", 0, OdValidator::None, "highest sub-index of 0x1018"},
    {0x1018, 1, "vendorId", T::U32, A::Const, 0, 0, 1, "-", 0, OdValidator::None, "CiA vendor ID (none assigned: 0)"},
    {0x1018, 2, "productCode", T::U32, A::Const, 0x10, 0x10, 1, "-", 0, OdValidator::None, "product code: the node ID of this ICD"},
    {0x1018, 3, "revisionNumber", T::U32, A::Const, 0x0001'000F, 0x0001'000F, 1, "-", 0, OdValidator::None, "major 1 (ICD layout), minor 15 (issue 15: CiA 301 communication objects)"},
    {0x1018, 4, "serialNumber", T::U32, A::Const, 1, 1, 1, "-", 0, OdValidator::None, "serial number (one emulated board)"},
    {0x2000, 0, "modeRequest", T::U8, A::ReadWrite, 0, 3, 1, "-", 0, OdValidator::None, "requested ADCS mode: 0 stand-by, 1 detumbling, 2 nominal, 3 safe"},
    {0x2001, 0, "currentMode", T::U8, A::ReadOnly, 0, 3, 1, "-", 0, OdValidator::None, "ADCS mode now (same coding as 0x2000)"},
    {0x2010, 0, "attitudeProfileHighestSub", T::U8, A::Const, 6, 6, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2010"},
    {0x2010, 1, "profileId", T::U8, A::ReadWrite, 0, 2, 1, "-", 0, OdValidator::None, "attitude profile: 0 S-01 stand-by, 1 D-01 detumbling, 2 N-01 nadir (JNANAM 'Attitude profiles')", 2},
    {0x2010, 2, "q_RO_w", T::I16, A::ReadWrite, -32767, 32767, 1.0 / 32767.0, "-", 0, OdValidator::None, "desired attitude w.r.t. the orbit frame, scalar (JNANAM x_desired = [1 0 0 0])", 32767},
    {0x2010, 3, "q_RO_x", T::I16, A::ReadWrite, -32767, 32767, 1.0 / 32767.0, "-", 0, OdValidator::None, "desired attitude, x"},
    {0x2010, 4, "q_RO_y", T::I16, A::ReadWrite, -32767, 32767, 1.0 / 32767.0, "-", 0, OdValidator::None, "desired attitude, y"},
    {0x2010, 5, "q_RO_z", T::I16, A::ReadWrite, -32767, 32767, 1.0 / 32767.0, "-", 0, OdValidator::None, "desired attitude, z"},
    {0x2010, 6, "profileApply", T::U8, A::WriteOnly, 1, 1, 1, "-", 0, OdValidator::None, "write 1: normalise sub 2..5 and apply the profile atomically"},
    {0x2100, 0, "controllerHighestSub", T::U8, A::Const, 12, 12, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2100"},
    {0x2100, 1, "kpGain_X", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD proportional gain x (JNANAM Kp_gain 17e-5)", 5},
    {0x2100, 2, "kpGain_Y", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD proportional gain y (JNANAM 161e-5)", 48},
    {0x2100, 3, "kpGain_Z", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD proportional gain z (JNANAM 139e-5)", 42},
    {0x2100, 4, "kdGain_X", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD derivative gain x (JNANAM Kd_gain 152e-4)", 4560},
    {0x2100, 5, "kdGain_Y", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD derivative gain y (JNANAM 117e-4)", 3510},
    {0x2100, 6, "kdGain_Z", T::U32, A::ReadWrite, 0, kU32Max, 1e-9, "-", 0, OdValidator::None, "PD derivative gain z (JNANAM 142e-4)", 4260},
    {0x2100, 7, "eclipseKpFactor", T::U16, A::ReadWrite, 0, 10000, 1e-3, "-", 0, OdValidator::None, "Kp multiplier in eclipse (JNANAM 1.2)", 1200},
    {0x2100, 8, "eclipseKdFactor", T::U16, A::ReadWrite, 0, 10000, 1e-3, "-", 0, OdValidator::None, "Kd multiplier in eclipse (JNANAM 2)", 2000},
    {0x2100, 9, "bdotGain", T::U32, A::ReadWrite, 0, kU32Max, 1e-3, "-", 0, OdValidator::None, "B-dot gain (JNANAM Kp_gain_bdot 1)", 0},
    {0x2100, 10, "maxDipole_X", T::U16, A::ReadWrite, 0, 10000, 1e-3, "A m^2", 0, OdValidator::None, "saturation dipole x (JNANAM 0.3)", 300},
    {0x2100, 11, "maxDipole_Y", T::U16, A::ReadWrite, 0, 10000, 1e-3, "A m^2", 0, OdValidator::None, "saturation dipole y (JNANAM 0.3)", 300},
    {0x2100, 12, "maxDipole_Z", T::U16, A::ReadWrite, 0, 10000, 1e-3, "A m^2", 0, OdValidator::None, "saturation dipole z, air coil (JNANAM 0.33)", 330},
    {0x2110, 0, "estimatorHighestSub", T::U8, A::Const, 4, 4, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2110"},
    {0x2110, 1, "magSigma", T::U32, A::ReadWrite, 10'000, 1'000'000'000, 1e-9, "rad", 0, OdValidator::None, "MEKF 1-sigma of the measured field direction (flight estimator.magSigma; JNANAM's m_noise sqrt(1.83e-6) is a field noise, docs/flight.md)", 15'000'000},
    {0x2110, 2, "sunSigma", T::U32, A::ReadWrite, 10'000, 1'000'000'000, 1e-9, "rad", 0, OdValidator::None, "MEKF 1-sigma of the measured sun direction (estimator.sunSigma; JNANAM css_noise 0.01)", 30'000'000},
    {0x2110, 3, "gyroArw", T::U32, A::ReadWrite, 100, 100'000'000, 1e-9, "rad/s/sqrt(Hz)", 0, OdValidator::None, "MEKF gyro angle random walk density (estimator.gyroArw; JNANAM gyro_noise 0.0026)", 300'000},
    {0x2110, 4, "gyroRrw", T::U32, A::ReadWrite, 1, 10'000'000, 1e-9, "rad/s^2/sqrt(Hz)", 0, OdValidator::None, "MEKF gyro bias random walk density (estimator.gyroRrw; JNANAM gyro_bias 7.757e-4)", 5'000},
    {0x2120, 0, "thresholdsHighestSub", T::U8, A::Const, 5, 5, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2120"},
    {0x2120, 1, "detumbleToNominalRate", T::U32, A::ReadWrite, 0, 10'000'000, 1e-6, "rad/s", 0, OdValidator::None, "per-axis rate below which detumbling -> nominal (JNANAM 0.035)", 35000},
    {0x2120, 2, "nominalToDetumbleRate", T::U32, A::ReadWrite, 0, 10'000'000, 1e-6, "rad/s", 0, OdValidator::None, "per-axis rate above which nominal -> detumbling (JNANAM 0.087)", 87000},
    {0x2120, 3, "standbyToDetumbleRate", T::U32, A::ReadWrite, 0, 10'000'000, 1e-6, "rad/s", 0, OdValidator::None, "rate magnitude above which stand-by -> detumbling (JNANAM 2.72)", 2720000},
    {0x2120, 4, "safeModeStateOfCharge", T::U16, A::ReadWrite, 0, 1000, 1e-3, "-", 0, OdValidator::None, "battery state of charge below which any mode -> safe (fraction)", 150},
    {0x2120, 5, "sensorTimeout", T::U16, A::ReadWrite, 1, 65535, 1e-3, "s", 0, OdValidator::None, "wait for the sensor PDOs of a cycle after SYNC", 50},
    {0x2130, 0, "timeHighestSub", T::U8, A::Const, 1, 1, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2130"},
    {0x2130, 1, "timeSetUtc", T::I64, A::WriteOnly, 0, kI64Max, 1e-9, "s", 0, OdValidator::None, "set the ADCS clock: UTC ns since 1970-01-01 (POSIX)"},
    {0x2200, 0, "statusHighestSub", T::U8, A::Const, 4, 4, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2200"},
    {0x2200, 1, "uptime", T::U32, A::ReadOnly, 0, kU32Max, 1, "s", 0, OdValidator::None, "seconds since boot"},
    {0x2200, 2, "cycleCount", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "control cycles executed"},
    {0x2200, 3, "lastSyncCounter", T::U8, A::ReadOnly, 0, 240, 1, "-", 0, OdValidator::None, "counter of the last SYNC (0 = none yet)"},
    {0x2200, 4, "activeProfile", T::U8, A::ReadOnly, 0, 2, 1, "-", 0, OdValidator::None, "profile in use (coding of 0x2010 sub 1)"},
    {0x2210, 0, "faultCountersHighestSub", T::U8, A::Const, 7, 7, 1, "-", 0, OdValidator::None, "highest sub-index of 0x2210"},
    {0x2210, 1, "missedDeadlines", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "cycles whose sensor set was incomplete at the deadline"},
    {0x2210, 2, "staleSensorFrames", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "sensor frames carrying an old SYNC counter"},
    {0x2210, 3, "syncErrors", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "repeated, skipped, stale or invalid SYNC counters"},
    {0x2210, 4, "invalidMeasurements", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "measurements flagged invalid or rejected"},
    {0x2210, 5, "estimatorResets", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "MEKF re-initialisations"},
    {0x2210, 6, "canErrors", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "error frames and undecodable frames"},
    {0x2210, 7, "sdoAborts", T::U32, A::ReadOnly, 0, kU32Max, 1, "-", 0, OdValidator::None, "SDO transfers aborted"},
    {0x3100, 0, "tleHighestSub", T::U8, A::Const, 3, 3, 1, "-", 0, OdValidator::None, "highest sub-index of 0x3100"},
    {0x3100, 1, "tleUpload", T::VisibleString, A::WriteOnly, 0, 0, 1, "-", 141, OdValidator::TlePair, "new TLE: line1 LF line2 [LF]; validated (format, checksums, same satellite) before it replaces the active one"},
    {0x3100, 2, "tleActive", T::VisibleString, A::ReadOnly, 0, 0, 1, "-", 141, OdValidator::None, "the TLE in use, same format"},
    {0x3100, 3, "tleEpoch", T::I64, A::ReadOnly, std::numeric_limits<std::int64_t>::min(), kI64Max, 1e-3, "s", 0, OdValidator::None, "epoch of the active TLE, UTC ms since 1970-01-01"},
};

// The emulated nodes: CiA 301 mandatory objects and the fixed 1000 ms heartbeat (docs/icd.md
// "Heartbeat timing"). One table per node (the product code is the node ID).
#define ADCS_EMULATED_NODE_OD(name, id)                                                                          \
  constexpr OdEntry name[] = {                                                                                     \
      {0x1000, 0, "deviceType", T::U32, A::Const, 0, 0, 1, "-", 0, OdValidator::None, "CiA 301 device type: no standard profile"}, \
      {0x1001, 0, "errorRegister", T::U8, A::ReadOnly, 0, 0xBF, 1, "-", 0, OdValidator::None, "CiA 301 error register (bit 6 reserved)"}, \
      {0x1017, 0, "producerHeartbeatTime", T::U16, A::Const, 1000, 1000, 1e-3, "s", 0, OdValidator::None, "heartbeat period 1000 ms, own timer in every NMT state (fixed: no SDO server)"}, \
      {0x1018, 0, "identityHighestSub", T::U8, A::Const, 4, 4, 1, "-", 0, OdValidator::None, "highest sub-index of 0x1018"}, \
      {0x1018, 1, "vendorId", T::U32, A::Const, 0, 0, 1, "-", 0, OdValidator::None, "CiA vendor ID (none assigned: 0)"}, \
      {0x1018, 2, "productCode", T::U32, A::Const, id, id, 1, "-", 0, OdValidator::None, "product code: the node ID of this ICD"}, \
      {0x1018, 3, "revisionNumber", T::U32, A::Const, 0x0001'000F, 0x0001'000F, 1, "-", 0, OdValidator::None, "major 1, minor 15"}, \
      {0x1018, 4, "serialNumber", T::U32, A::Const, 1, 1, 1, "-", 0, OdValidator::None, "serial number (one emulated board)"}, \
  }
ADCS_EMULATED_NODE_OD(kObcOd, 0x01);
ADCS_EMULATED_NODE_OD(kBmx160Od, 0x11);
ADCS_EMULATED_NODE_OD(kSunEpsOd, 0x12);
ADCS_EMULATED_NODE_OD(kMtqOd, 0x13);
ADCS_EMULATED_NODE_OD(kGnssOd, 0x14);
#undef ADCS_EMULATED_NODE_OD

}  // namespace

std::span<const OdEntry> emulatedNodeObjectDictionary(NodeId node) {
  switch (node) {
    case NodeId::Obc: return kObcOd;
    case NodeId::Bmx160: return kBmx160Od;
    case NodeId::SunEps: return kSunEpsOd;
    case NodeId::Mtq: return kMtqOd;
    case NodeId::Gnss: return kGnssOd;
    case NodeId::Adcs: break;
  }
  return {};
}

std::size_t odTypeSize(OdType t) {
  switch (t) {
    case T::Boolean: case T::U8: case T::I8: return 1;
    case T::U16: case T::I16: return 2;
    case T::U32: case T::I32: return 4;
    case T::U64: case T::I64: return 8;
    case T::VisibleString: return 0;
  }
  return 0;
}

bool odReadable(OdAccess a) { return a != A::WriteOnly; }
bool odWritable(OdAccess a) { return a == A::WriteOnly || a == A::ReadWrite; }

std::string_view toString(OdType t) {
  switch (t) {
    case T::Boolean: return "BOOLEAN";
    case T::U8: return "UNSIGNED8";
    case T::U16: return "UNSIGNED16";
    case T::U32: return "UNSIGNED32";
    case T::U64: return "UNSIGNED64";
    case T::I8: return "INTEGER8";
    case T::I16: return "INTEGER16";
    case T::I32: return "INTEGER32";
    case T::I64: return "INTEGER64";
    case T::VisibleString: return "VISIBLE_STRING";
  }
  return "?";
}

std::string_view toString(OdAccess a) {
  switch (a) {
    case A::ReadOnly: return "ro";
    case A::WriteOnly: return "wo";
    case A::ReadWrite: return "rw";
    case A::Const: return "const";
  }
  return "?";
}

std::span<const OdEntry> adcsObjectDictionary() { return kAdcsOd; }

const OdEntry* findOdEntry(std::span<const OdEntry> od, SdoAddress a) {
  for (const auto& e : od) {
    if (e.index == a.index && e.subindex == a.subindex) return &e;
  }
  return nullptr;
}

bool odIndexExists(std::span<const OdEntry> od, std::uint16_t index) {
  for (const auto& e : od) {
    if (e.index == index) return true;
  }
  return false;
}

tl::expected<std::int64_t, SdoAbortCode> odRawFromBytes(const OdEntry& e, std::span<const std::uint8_t> bytes) {
  const std::size_t n = odTypeSize(e.type);
  if (n == 0) return tl::unexpected(SdoAbortCode::LengthMismatch);
  if (bytes.size() > n) return tl::unexpected(SdoAbortCode::LengthTooHigh);
  if (bytes.size() < n) return tl::unexpected(SdoAbortCode::LengthTooLow);
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < n; ++i) u |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  switch (e.type) {
    case T::I8: return static_cast<std::int64_t>(static_cast<std::int8_t>(u));
    case T::I16: return static_cast<std::int64_t>(static_cast<std::int16_t>(u));
    case T::I32: return static_cast<std::int64_t>(static_cast<std::int32_t>(u));
    default: return static_cast<std::int64_t>(u);  // unsigned (U64 above INT64_MAX wraps: no such entry)
  }
}

tl::expected<std::size_t, SdoAbortCode> odBytesFromRaw(const OdEntry& e, std::int64_t raw, std::span<std::uint8_t> out) {
  const std::size_t n = odTypeSize(e.type);
  if (n == 0) return tl::unexpected(SdoAbortCode::LengthMismatch);
  if (out.size() < n) return tl::unexpected(SdoAbortCode::OutOfMemory);
  const auto u = static_cast<std::uint64_t>(raw);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFFu);
  return n;
}

tl::expected<std::int64_t, SdoAbortCode> odRawFromPhysical(const OdEntry& e, double physical) {
  if (odTypeSize(e.type) == 0 || !std::isfinite(physical) || e.scale == 0.0) {
    return tl::unexpected(SdoAbortCode::InvalidValue);
  }
  const double r = std::round(physical / e.scale);
  if (r > static_cast<double>(e.maxRaw)) return tl::unexpected(SdoAbortCode::ValueTooHigh);
  if (r < static_cast<double>(e.minRaw)) return tl::unexpected(SdoAbortCode::ValueTooLow);
  return static_cast<std::int64_t>(r);
}

double odPhysicalFromRaw(const OdEntry& e, std::int64_t raw) { return static_cast<double>(raw) * e.scale; }

tl::expected<void, SdoAbortCode> odCheckWrite(const OdEntry& e, std::span<const std::uint8_t> bytes) {
  if (!odWritable(e.access)) return tl::unexpected(SdoAbortCode::ReadOnly);
  if (e.type == T::VisibleString) {
    if (bytes.size() > e.maxSize) return tl::unexpected(SdoAbortCode::LengthTooHigh);
    if (bytes.empty()) return tl::unexpected(SdoAbortCode::LengthTooLow);
    if (e.validator == OdValidator::TlePair) {
      const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      if (!validateTlePair(text)) return tl::unexpected(SdoAbortCode::InvalidValue);
    }
    return {};
  }
  auto raw = odRawFromBytes(e, bytes);
  if (!raw) return tl::unexpected(raw.error());
  if (e.type == T::Boolean && *raw > 1) return tl::unexpected(SdoAbortCode::InvalidValue);
  if (*raw > e.maxRaw) return tl::unexpected(SdoAbortCode::ValueTooHigh);
  if (*raw < e.minRaw) return tl::unexpected(SdoAbortCode::ValueTooLow);
  return {};
}

}  // namespace adcs::protocol
