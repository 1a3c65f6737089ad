#pragma once
// CiA 306 electronic data sheets (EDS) of the nodes of this ICD, written from their object-dictionary
// tables (object_dictionary.hpp), so the table is the one source of the SDO server, the docs/icd.md OD
// table and the EDS files (protocol/icd/*.eds, generated at build time by `adcs-icd eds`, committed copies
// checked equal by test_protocol_eds_current). docs/icd.md "EDS files" says how to load them.
#include <span>
#include <string>
#include <string_view>

#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/object_dictionary.hpp"

namespace adcs::protocol {

struct EdsDevice {
  NodeId node = NodeId::Adcs;
  std::string_view fileName;     // "adcs.eds"
  std::string_view productName;  // [DeviceInfo] ProductName
  std::string_view description;  // [FileInfo] Description
  bool nmtMaster = false;        // the OBC: SimpleBootUpMaster
  std::span<const OdEntry> od;   // NrOfRXPDO / NrOfTXPDO: its 0x1400.. / 0x1800.. objects
};

// Every node of the ICD: the ADCS (adcs-fsw) and the five adcs-plantd emulates.
std::span<const EdsDevice> icdEdsDevices();
const EdsDevice* findEdsDevice(std::string_view fileStem);  // "adcs", "bmx160", ...

// The EDS text (CRLF line ends are not used: LF, which every common tool accepts).
std::string writeEds(const EdsDevice& d);

// CiA 301 data type codes (the object-dictionary indices of the standard data types).
std::uint16_t edsDataType(OdType t);

}  // namespace adcs::protocol
