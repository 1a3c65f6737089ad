// CiA 301 SDO protocol data units (expedited + segmented transfer, abort). Bit layout of byte 0 per
// CiA 301 "SDO protocols": ccs/scs in bits 7..5, then t (bit 4), n, e, s / c as the service defines.
#include "adcs/protocol/sdo.hpp"

#include <type_traits>

namespace adcs::protocol {
namespace {

using P = SdoPayload;

SdoAddress addressOf(const P& p) {
  return SdoAddress{static_cast<std::uint16_t>(p[1] | (p[2] << 8)), p[3]};
}
void putAddress(P& p, SdoAddress a) {
  p[1] = static_cast<std::uint8_t>(a.index & 0xFFu);
  p[2] = static_cast<std::uint8_t>(a.index >> 8);
  p[3] = a.subindex;
}
std::uint32_t u32At4(const P& p) {
  return static_cast<std::uint32_t>(p[4]) | (static_cast<std::uint32_t>(p[5]) << 8) |
         (static_cast<std::uint32_t>(p[6]) << 16) | (static_cast<std::uint32_t>(p[7]) << 24);
}
void putU32At4(P& p, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) p[4 + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
tl::unexpected<SdoFrameError> err(SdoFrameErrc c) { return tl::unexpected(SdoFrameError{c}); }

// Shared by initiate download request and initiate upload response (same e/s/n layout).
struct Initiate {
  bool expedited;
  bool sizeIndicated;
  std::uint32_t size;
  std::array<std::uint8_t, 4> data;
};
tl::expected<Initiate, SdoFrameError> decodeInitiate(const P& p) {
  const std::uint8_t b = p[0];
  if ((b & 0x10) != 0) return err(SdoFrameErrc::ReservedBits);
  const bool e = (b & 0x02) != 0;
  const bool s = (b & 0x01) != 0;
  const std::uint8_t n = static_cast<std::uint8_t>((b >> 2) & 0x03);
  Initiate r{e, s, 0, {p[4], p[5], p[6], p[7]}};
  if (e) {
    if (s) {
      r.size = 4u - n;
      for (std::size_t i = r.size; i < 4; ++i) r.data[i] = 0;  // bytes without data carry no meaning
    } else if (n != 0) {
      return err(SdoFrameErrc::ReservedBits);
    }
  } else {
    if (n != 0) return err(SdoFrameErrc::ReservedBits);
    r.size = s ? u32At4(p) : 0;
    r.data = {};
  }
  return r;
}
void encodeInitiate(P& p, std::uint8_t cs, bool e, bool s, std::uint32_t size, const std::array<std::uint8_t, 4>& data) {
  std::uint8_t b = static_cast<std::uint8_t>(cs << 5);
  if (e) {
    b = static_cast<std::uint8_t>(b | 0x02);
    if (s && size >= 1 && size <= 4) b = static_cast<std::uint8_t>(b | 0x01 | ((4u - size) << 2));
    for (std::size_t i = 0; i < 4; ++i) p[4 + i] = (!s || i < size) ? data[i] : 0;
  } else {
    if (s) {
      b = static_cast<std::uint8_t>(b | 0x01);
      putU32At4(p, size);
    }
  }
  p[0] = b;
}

struct Segment {
  bool toggle;
  bool last;
  std::uint8_t length;
  std::array<std::uint8_t, 7> data;
};
Segment decodeSegment(const P& p) {
  const std::uint8_t b = p[0];
  Segment s{(b & 0x10) != 0, (b & 0x01) != 0, static_cast<std::uint8_t>(7 - ((b >> 1) & 0x07)), {}};
  for (std::size_t i = 0; i < 7; ++i) s.data[i] = i < s.length ? p[1 + i] : 0;
  return s;
}
void encodeSegment(P& p, std::uint8_t cs, bool toggle, bool last, std::uint8_t length, const std::array<std::uint8_t, 7>& data) {
  const std::uint8_t len = length > 7 ? std::uint8_t{7} : length;
  p[0] = static_cast<std::uint8_t>((cs << 5) | (toggle ? 0x10 : 0) | ((7 - len) << 1) | (last ? 0x01 : 0));
  for (std::size_t i = 0; i < 7; ++i) p[1 + i] = i < len ? data[i] : 0;
}

tl::expected<SdoAbortTransfer, SdoFrameError> decodeAbort(const P& p) {
  if ((p[0] & 0x1F) != 0) return err(SdoFrameErrc::ReservedBits);
  return SdoAbortTransfer{addressOf(p), u32At4(p)};
}
void encodeAbort(P& p, const SdoAbortTransfer& a) {
  p[0] = 0x80;
  putAddress(p, a.address);
  putU32At4(p, a.code);
}

}  // namespace

std::string_view describe(SdoAbortCode c) {
  switch (c) {
    case SdoAbortCode::ToggleBitNotAlternated: return "toggle bit not alternated";
    case SdoAbortCode::Timeout: return "SDO protocol timed out";
    case SdoAbortCode::InvalidCommand: return "client/server command specifier not valid or unknown";
    case SdoAbortCode::OutOfMemory: return "out of memory";
    case SdoAbortCode::UnsupportedAccess: return "unsupported access to an object";
    case SdoAbortCode::WriteOnly: return "attempt to read a write only object";
    case SdoAbortCode::ReadOnly: return "attempt to write a read only object";
    case SdoAbortCode::ObjectDoesNotExist: return "object does not exist in the object dictionary";
    case SdoAbortCode::LengthMismatch: return "data type does not match, length of service parameter does not match";
    case SdoAbortCode::LengthTooHigh: return "data type does not match, length of service parameter too high";
    case SdoAbortCode::LengthTooLow: return "data type does not match, length of service parameter too low";
    case SdoAbortCode::SubindexDoesNotExist: return "sub-index does not exist";
    case SdoAbortCode::InvalidValue: return "invalid value for parameter";
    case SdoAbortCode::ValueTooHigh: return "value of parameter written too high";
    case SdoAbortCode::ValueTooLow: return "value of parameter written too low";
    case SdoAbortCode::GeneralError: return "general error";
    case SdoAbortCode::CannotStore: return "data cannot be transferred or stored to the application";
    case SdoAbortCode::CannotStoreLocalControl: return "data cannot be transferred or stored because of local control";
    case SdoAbortCode::CannotStoreDeviceState: return "data cannot be transferred or stored because of the present device state";
    case SdoAbortCode::ParameterIncompatibility: return "general parameter incompatibility";
  }
  return "unknown abort code";
}

tl::expected<SdoClientPdu, SdoFrameError> decodeSdoClientPdu(const SdoPayload& p) {
  const std::uint8_t ccs = static_cast<std::uint8_t>(p[0] >> 5);
  switch (ccs) {
    case 0: {
      const Segment s = decodeSegment(p);
      return SdoDownloadSegment{s.toggle, s.last, s.length, s.data};
    }
    case 1: {
      auto i = decodeInitiate(p);
      if (!i) return tl::unexpected(i.error());
      return SdoInitiateDownload{addressOf(p), i->expedited, i->sizeIndicated, i->size, i->data};
    }
    case 2:
      if ((p[0] & 0x1F) != 0) return err(SdoFrameErrc::ReservedBits);
      return SdoInitiateUpload{addressOf(p)};
    case 3:
      if ((p[0] & 0x0F) != 0) return err(SdoFrameErrc::ReservedBits);
      return SdoUploadSegmentRequest{(p[0] & 0x10) != 0};
    case 4: {
      auto a = decodeAbort(p);
      if (!a) return tl::unexpected(a.error());
      return *a;
    }
    default: return err(SdoFrameErrc::UnsupportedCommand);  // 5, 6 block transfer; 7 undefined
  }
}

tl::expected<SdoServerPdu, SdoFrameError> decodeSdoServerPdu(const SdoPayload& p) {
  const std::uint8_t scs = static_cast<std::uint8_t>(p[0] >> 5);
  switch (scs) {
    case 0: {
      const Segment s = decodeSegment(p);
      return SdoUploadSegment{s.toggle, s.last, s.length, s.data};
    }
    case 1:
      if ((p[0] & 0x0F) != 0) return err(SdoFrameErrc::ReservedBits);
      return SdoDownloadSegmentResponse{(p[0] & 0x10) != 0};
    case 2: {
      auto i = decodeInitiate(p);
      if (!i) return tl::unexpected(i.error());
      return SdoInitiateUploadResponse{addressOf(p), i->expedited, i->sizeIndicated, i->size, i->data};
    }
    case 3:
      if ((p[0] & 0x1F) != 0) return err(SdoFrameErrc::ReservedBits);
      return SdoInitiateDownloadResponse{addressOf(p)};
    case 4: {
      auto a = decodeAbort(p);
      if (!a) return tl::unexpected(a.error());
      return *a;
    }
    default: return err(SdoFrameErrc::UnsupportedCommand);
  }
}

SdoPayload encodeSdoClientPdu(const SdoClientPdu& pdu) {
  P p{};
  std::visit(
      [&p](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, SdoInitiateDownload>) {
          encodeInitiate(p, 1, m.expedited, m.sizeIndicated, m.size, m.data);
          putAddress(p, m.address);
        } else if constexpr (std::is_same_v<T, SdoDownloadSegment>) {
          encodeSegment(p, 0, m.toggle, m.last, m.length, m.data);
        } else if constexpr (std::is_same_v<T, SdoInitiateUpload>) {
          p[0] = 0x40;
          putAddress(p, m.address);
        } else if constexpr (std::is_same_v<T, SdoUploadSegmentRequest>) {
          p[0] = static_cast<std::uint8_t>(0x60 | (m.toggle ? 0x10 : 0));
        } else {
          encodeAbort(p, m);
        }
      },
      pdu);
  return p;
}

SdoPayload encodeSdoServerPdu(const SdoServerPdu& pdu) {
  P p{};
  std::visit(
      [&p](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, SdoInitiateDownloadResponse>) {
          p[0] = 0x60;
          putAddress(p, m.address);
        } else if constexpr (std::is_same_v<T, SdoDownloadSegmentResponse>) {
          p[0] = static_cast<std::uint8_t>(0x20 | (m.toggle ? 0x10 : 0));
        } else if constexpr (std::is_same_v<T, SdoInitiateUploadResponse>) {
          encodeInitiate(p, 2, m.expedited, m.sizeIndicated, m.size, m.data);
          putAddress(p, m.address);
        } else if constexpr (std::is_same_v<T, SdoUploadSegment>) {
          encodeSegment(p, 0, m.toggle, m.last, m.length, m.data);
        } else {
          encodeAbort(p, m);
        }
      },
      pdu);
  return p;
}

CanFrame makeSdoRequestFrame(NodeId server, const SdoClientPdu& pdu) {
  CanFrame f;
  f.id = cobId(fc::kSdoRx, server);
  f.dlc = 8;
  f.data = encodeSdoClientPdu(pdu);
  return f;
}

CanFrame makeSdoResponseFrame(NodeId server, const SdoServerPdu& pdu) {
  CanFrame f;
  f.id = cobId(fc::kSdoTx, server);
  f.dlc = 8;
  f.data = encodeSdoServerPdu(pdu);
  return f;
}

}  // namespace adcs::protocol
