#pragma once
// Human-readable EMCY contents (CiA 301 EMCY, docs/icd.md "0x080 + ID Emergency"): the error code's
// name, the error register bits (OD 0x1001), and the ADCS fault code of byte 3 (docs/running.md: the
// flight software's fault codes; the bench sees the ADCS as a black box, so it keeps its own table).
#include <cstdint>
#include <string>
#include <string_view>

namespace adcs::bench::watch {

// "heartbeat error", "RPDO timeout", ...; a code outside the ICD's list gets its CiA 301 class
// ("device software (class 0x6000)") or "unknown code".
std::string emcyCodeText(std::uint16_t code);
// "generic, communication"; "none" for 0.
std::string errorRegisterText(std::uint8_t reg);
// ADCS (node 0x10) manufacturer byte 3: "SYNC lost", "sensor heartbeat lost", ...; "" for 0.
std::string adcsFaultText(std::uint8_t code);

}  // namespace adcs::bench::watch
