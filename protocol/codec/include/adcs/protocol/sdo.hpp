#pragma once
// CiA 301 SDO frame codec: expedited and segmented upload/download, abort. (Block transfer is not
// supported: its command specifiers are answered with abort 0x05040001.)
// The 8-byte SDO payload travels in SdoRequest (0x600+id) / SdoResponse (0x580+id) frames (codec.hpp).
#include <array>
#include <cstdint>
#include <string_view>
#include <variant>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/ids.hpp"

namespace adcs::protocol {

// CiA 301 SDO abort codes (Table "SDO abort codes") used by this ICD.
enum class SdoAbortCode : std::uint32_t {
  ToggleBitNotAlternated = 0x0503'0000,
  Timeout = 0x0504'0000,
  InvalidCommand = 0x0504'0001,
  OutOfMemory = 0x0504'0005,
  UnsupportedAccess = 0x0601'0000,
  WriteOnly = 0x0601'0001,   // attempt to read a write-only object
  ReadOnly = 0x0601'0002,    // attempt to write a read-only object
  ObjectDoesNotExist = 0x0602'0000,
  ParameterIncompatibility = 0x0604'0043,  // general parameter incompatibility (e.g. 0x1016 naming a node twice)
  LengthMismatch = 0x0607'0010,
  LengthTooHigh = 0x0607'0012,
  LengthTooLow = 0x0607'0013,
  SubindexDoesNotExist = 0x0609'0011,
  InvalidValue = 0x0609'0030,            // e.g. an uploaded TLE that fails validation
  ValueTooHigh = 0x0609'0031,
  ValueTooLow = 0x0609'0032,
  GeneralError = 0x0800'0000,
  CannotStore = 0x0800'0020,             // application refused to store (OdHandler)
  CannotStoreLocalControl = 0x0800'0021,
  CannotStoreDeviceState = 0x0800'0022,  // e.g. mode request refused in the present state
};
std::string_view describe(SdoAbortCode c);  // CiA 301 text; "unknown abort code" for others
constexpr std::uint32_t toRaw(SdoAbortCode c) { return static_cast<std::uint32_t>(c); }

struct SdoAddress {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  friend bool operator==(const SdoAddress&, const SdoAddress&) = default;
};

// ------------------------------------------------------------ client -> server PDUs
struct SdoInitiateDownload {  // ccs = 1
  SdoAddress address;
  bool expedited = false;
  bool sizeIndicated = false;
  std::uint32_t size = 0;              // expedited: 1..4 (when indicated); segmented: total bytes
  std::array<std::uint8_t, 4> data{};  // expedited payload
  friend bool operator==(const SdoInitiateDownload&, const SdoInitiateDownload&) = default;
};
struct SdoDownloadSegment {  // ccs = 0
  bool toggle = false;
  bool last = false;                   // c bit: no more segments
  std::uint8_t length = 7;             // 1..7 valid bytes (7 - n); 0 only tolerated as encoded n=7 (none)
  std::array<std::uint8_t, 7> data{};
  friend bool operator==(const SdoDownloadSegment&, const SdoDownloadSegment&) = default;
};
struct SdoInitiateUpload {  // ccs = 2
  SdoAddress address;
  friend bool operator==(const SdoInitiateUpload&, const SdoInitiateUpload&) = default;
};
struct SdoUploadSegmentRequest {  // ccs = 3
  bool toggle = false;
  friend bool operator==(const SdoUploadSegmentRequest&, const SdoUploadSegmentRequest&) = default;
};
struct SdoAbortTransfer {  // cs = 4, both directions
  SdoAddress address;
  std::uint32_t code = 0;  // raw: peers may send codes this ICD does not list
  friend bool operator==(const SdoAbortTransfer&, const SdoAbortTransfer&) = default;
};

// ------------------------------------------------------------ server -> client PDUs
struct SdoInitiateDownloadResponse {  // scs = 3
  SdoAddress address;
  friend bool operator==(const SdoInitiateDownloadResponse&, const SdoInitiateDownloadResponse&) = default;
};
struct SdoDownloadSegmentResponse {  // scs = 1
  bool toggle = false;
  friend bool operator==(const SdoDownloadSegmentResponse&, const SdoDownloadSegmentResponse&) = default;
};
struct SdoInitiateUploadResponse {  // scs = 2
  SdoAddress address;
  bool expedited = false;
  bool sizeIndicated = false;
  std::uint32_t size = 0;
  std::array<std::uint8_t, 4> data{};
  friend bool operator==(const SdoInitiateUploadResponse&, const SdoInitiateUploadResponse&) = default;
};
struct SdoUploadSegment {  // scs = 0
  bool toggle = false;
  bool last = false;
  std::uint8_t length = 7;
  std::array<std::uint8_t, 7> data{};
  friend bool operator==(const SdoUploadSegment&, const SdoUploadSegment&) = default;
};

using SdoClientPdu = std::variant<SdoInitiateDownload, SdoDownloadSegment, SdoInitiateUpload,
                                  SdoUploadSegmentRequest, SdoAbortTransfer>;
using SdoServerPdu = std::variant<SdoInitiateDownloadResponse, SdoDownloadSegmentResponse,
                                  SdoInitiateUploadResponse, SdoUploadSegment, SdoAbortTransfer>;

enum class SdoFrameErrc : std::uint8_t {
  UnsupportedCommand,  // command specifier not defined for this direction, or block transfer
  ReservedBits,        // reserved bits set / inconsistent size fields (e.g. expedited n with s=0 and n!=0)
};
struct SdoFrameError {
  SdoFrameErrc code = SdoFrameErrc::UnsupportedCommand;
  friend bool operator==(const SdoFrameError&, const SdoFrameError&) = default;
};

using SdoPayload = std::array<std::uint8_t, 8>;
tl::expected<SdoClientPdu, SdoFrameError> decodeSdoClientPdu(const SdoPayload& payload);
tl::expected<SdoServerPdu, SdoFrameError> decodeSdoServerPdu(const SdoPayload& payload);
SdoPayload encodeSdoClientPdu(const SdoClientPdu& pdu);
SdoPayload encodeSdoServerPdu(const SdoServerPdu& pdu);

// Whole frames on the COB-IDs of `server` (0x600+id requests, 0x580+id responses).
CanFrame makeSdoRequestFrame(NodeId server, const SdoClientPdu& pdu);
CanFrame makeSdoResponseFrame(NodeId server, const SdoServerPdu& pdu);

// Transfer timeout used by both state machines unless configured otherwise (CiA 301 leaves it to the
// application; 1 s is 10 control periods and far above any bus latency here).
inline constexpr std::int64_t kSdoDefaultTimeout_ns = 1'000'000'000;
// Largest object this ICD transfers (the TLE pair is 139..141 bytes).
inline constexpr std::size_t kSdoMaxObjectSize = 256;

}  // namespace adcs::protocol
