// SDO client: drives one expedited or segmented transfer against a server (CiA 301 "SDO protocols").
#include "adcs/protocol/sdo_client.hpp"

#include <algorithm>
#include <type_traits>

namespace adcs::protocol {

SdoClient::SdoClient(NodeId server, std::int64_t timeout_ns) : server_(server), timeout_ns_(timeout_ns) {}

tl::expected<CanFrame, SdoClientErrc> SdoClient::startDownload(SdoAddress a, std::span<const std::uint8_t> bytes,
                                                               std::int64_t now_ns) {
  if (busy()) return tl::unexpected(SdoClientErrc::Busy);
  if (bytes.empty()) return tl::unexpected(SdoClientErrc::EmptyData);
  if (bytes.size() > buffer_.size()) return tl::unexpected(SdoClientErrc::TooLarge);
  std::copy(bytes.begin(), bytes.end(), buffer_.begin());
  state_ = SdoTransferState::InProgress;
  op_ = Op::Download;
  address_ = a;
  toggle_ = false;
  initiated_ = false;
  lastSegmentSent_ = false;
  total_ = bytes.size();
  sent_ = 0;
  received_ = 0;
  lastActivity_ns_ = now_ns;
  SdoInitiateDownload req{a, false, true, static_cast<std::uint32_t>(total_), {}};
  if (total_ <= 4) {
    req.expedited = true;
    std::copy_n(buffer_.begin(), total_, req.data.begin());
  }
  return makeSdoRequestFrame(server_, req);
}

tl::expected<CanFrame, SdoClientErrc> SdoClient::startUpload(SdoAddress a, std::int64_t now_ns) {
  if (busy()) return tl::unexpected(SdoClientErrc::Busy);
  state_ = SdoTransferState::InProgress;
  op_ = Op::Upload;
  address_ = a;
  toggle_ = false;
  initiated_ = false;
  total_ = 0;
  sent_ = 0;
  received_ = 0;
  uploadSizeIndicated_ = false;
  lastActivity_ns_ = now_ns;
  return makeSdoRequestFrame(server_, SdoInitiateUpload{a});
}

SdoClientStep SdoClient::fail(std::uint32_t code, bool byServer, bool sendAbort) {
  state_ = SdoTransferState::Aborted;
  op_ = Op::None;
  received_ = 0;
  SdoClientStep s;
  s.state = state_;
  s.abortCode = code;
  s.abortedByServer = byServer;
  if (sendAbort) s.toSend = makeSdoRequestFrame(server_, SdoAbortTransfer{address_, code});
  return s;
}

SdoClientStep SdoClient::sendNextDownloadSegment() {
  SdoDownloadSegment seg;
  seg.toggle = toggle_;
  const std::size_t n = std::min<std::size_t>(7, total_ - sent_);
  seg.length = static_cast<std::uint8_t>(n);
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(sent_), n, seg.data.begin());
  sent_ += n;
  seg.last = sent_ >= total_;
  lastSegmentSent_ = seg.last;
  return SdoClientStep{state_, makeSdoRequestFrame(server_, seg), std::nullopt, false};
}

std::optional<CanFrame> SdoClient::cancel(SdoAbortCode code) {
  if (!busy()) return std::nullopt;
  return fail(toRaw(code), false, true).toSend;
}

SdoClientStep SdoClient::poll(std::int64_t now_ns) {
  if (busy() && now_ns - lastActivity_ns_ > timeout_ns_) return fail(toRaw(SdoAbortCode::Timeout), false, true);
  return SdoClientStep{state_, std::nullopt, std::nullopt, false};
}

SdoClientStep SdoClient::onFrame(const CanFrame& frame, std::int64_t now_ns) {
  const SdoClientStep unchanged{state_, std::nullopt, std::nullopt, false};
  if (frame.id != cobId(fc::kSdoTx, server_) || frame.extended || frame.error || frame.rtr) return unchanged;
  if (!busy()) return unchanged;  // late or unsolicited response: nothing to do
  if (frame.dlc != 8) return fail(toRaw(SdoAbortCode::InvalidCommand), false, true);
  auto pdu = decodeSdoServerPdu(frame.data);
  if (!pdu) return fail(toRaw(SdoAbortCode::InvalidCommand), false, true);
  lastActivity_ns_ = now_ns;
  const auto invalid = [this] { return fail(toRaw(SdoAbortCode::InvalidCommand), false, true); };
  const auto done = [this] {
    state_ = SdoTransferState::Completed;
    op_ = Op::None;
    return SdoClientStep{state_, std::nullopt, std::nullopt, false};
  };

  if (const auto* a = std::get_if<SdoAbortTransfer>(&*pdu)) return fail(a->code, true, false);

  if (op_ == Op::Download) {
    if (!initiated_) {
      const auto* r = std::get_if<SdoInitiateDownloadResponse>(&*pdu);
      if (r == nullptr || !(r->address == address_)) return invalid();
      if (total_ <= 4) return done();
      initiated_ = true;
      toggle_ = false;
      return sendNextDownloadSegment();
    }
    const auto* r = std::get_if<SdoDownloadSegmentResponse>(&*pdu);
    if (r == nullptr) return invalid();
    if (r->toggle != toggle_) return fail(toRaw(SdoAbortCode::ToggleBitNotAlternated), false, true);
    if (lastSegmentSent_) return done();
    toggle_ = !toggle_;
    return sendNextDownloadSegment();
  }

  // Upload.
  if (!initiated_) {
    const auto* r = std::get_if<SdoInitiateUploadResponse>(&*pdu);
    if (r == nullptr || !(r->address == address_)) return invalid();
    if (r->expedited) {
      const std::size_t n = r->sizeIndicated ? r->size : 4;
      std::copy_n(r->data.begin(), n, buffer_.begin());
      received_ = n;
      return done();
    }
    if (r->sizeIndicated && r->size > buffer_.size()) return fail(toRaw(SdoAbortCode::OutOfMemory), false, true);
    uploadSizeIndicated_ = r->sizeIndicated;
    total_ = r->sizeIndicated ? r->size : 0;
    initiated_ = true;
    toggle_ = false;
    return SdoClientStep{state_, makeSdoRequestFrame(server_, SdoUploadSegmentRequest{toggle_}), std::nullopt, false};
  }
  const auto* seg = std::get_if<SdoUploadSegment>(&*pdu);
  if (seg == nullptr) return invalid();
  if (seg->toggle != toggle_) return fail(toRaw(SdoAbortCode::ToggleBitNotAlternated), false, true);
  const std::size_t limit = uploadSizeIndicated_ ? total_ : buffer_.size();
  if (received_ + seg->length > limit) return fail(toRaw(SdoAbortCode::LengthTooHigh), false, true);
  std::copy_n(seg->data.begin(), seg->length, buffer_.begin() + static_cast<std::ptrdiff_t>(received_));
  received_ += seg->length;
  if (seg->last) {
    if (uploadSizeIndicated_ && received_ != total_) return fail(toRaw(SdoAbortCode::LengthTooLow), false, true);
    return done();
  }
  toggle_ = !toggle_;
  return SdoClientStep{state_, makeSdoRequestFrame(server_, SdoUploadSegmentRequest{toggle_}), std::nullopt, false};
}

}  // namespace adcs::protocol
