#include "adcs/bench/watch/emcy_text.hpp"

#include <fmt/format.h>

#include "adcs/protocol/messages.hpp"

namespace adcs::bench::watch {
namespace e = adcs::protocol::emcy;

std::string emcyCodeText(std::uint16_t code) {
  switch (code) {
    case e::kErrorReset: return "error reset / no error";
    case e::kGeneric: return "generic error";
    case e::kCurrent: return "current";
    case e::kVoltage: return "voltage";
    case e::kTemperature: return "temperature";
    case e::kDeviceHardware: return "device hardware";
    case e::kDeviceSoftware: return "device software";
    case e::kAdditionalModules: return "additional modules";
    case e::kMonitoring: return "monitoring";
    case e::kCanOverrun: return "CAN overrun (objects lost)";
    case e::kCanErrorPassive: return "CAN in error passive mode";
    case e::kHeartbeatError: return "life guard / heartbeat error";
    case e::kCanRecoveredBusOff: return "recovered from bus-off";
    case e::kProtocolError: return "protocol error";
    case e::kPdoLengthError: return "PDO not processed: length error";
    case e::kPdoLengthExceeded: return "PDO length exceeded";
    case e::kRpdoTimeout: return "RPDO timeout";
    case e::kExternal: return "external error";
    case e::kDeviceSpecific: return "device specific";
    default: break;
  }
  // CiA 301 classes by the high byte / nibble.
  const std::uint16_t cls = code & 0xF000u;
  static constexpr std::pair<std::uint16_t, const char*> kClasses[] = {
      {0x1000, "generic"},        {0x2000, "current"},    {0x3000, "voltage"},
      {0x4000, "temperature"},    {0x5000, "device hardware"}, {0x6000, "device software"},
      {0x7000, "additional modules"}, {0x8000, "monitoring"}, {0x9000, "external"},
      {0xF000, "additional functions / device specific"}};
  for (const auto& [c, name] : kClasses) {
    if (c == cls) return fmt::format("{} (class 0x{:04X}, code not in the ICD)", name, c);
  }
  return "unknown code (not in CiA 301 or the ICD)";
}

std::string errorRegisterText(std::uint8_t reg) {
  if (reg == 0) return "none";
  static constexpr std::pair<std::uint8_t, const char*> kBits[] = {
      {e::kRegGeneric, "generic"},         {e::kRegCurrent, "current"},
      {e::kRegVoltage, "voltage"},         {e::kRegTemperature, "temperature"},
      {e::kRegCommunication, "communication"}, {e::kRegDeviceProfile, "device profile"},
      {0x40, "reserved bit 6"},            {e::kRegManufacturer, "manufacturer"}};
  std::string out;
  for (const auto& [bit, name] : kBits) {
    if ((reg & bit) == 0) continue;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::string adcsFaultText(std::uint8_t code) {
  // docs/running.md "Watchdogs" (flight/app executive.hpp kFault*).
  switch (code) {
    case 0x00: return "";
    case 0x01: return "SYNC lost";
    case 0x02: return "sensor heartbeat lost";
    case 0x03: return "deadline missed";
    case 0x04: return "mode change";
    default: return fmt::format("ADCS fault 0x{:02X} (not documented)", code);
  }
}

}  // namespace adcs::bench::watch
