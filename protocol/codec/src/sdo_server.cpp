// SDO server: expedited and segmented download/upload against an OD table + OdHandler (CiA 301
// "SDO protocols"). All failures end the transfer with an abort frame carrying a CiA abort code.
#include "adcs/protocol/sdo_server.hpp"

#include <algorithm>
#include <type_traits>

namespace adcs::protocol {

SdoServer::SdoServer(NodeId self, std::span<const OdEntry> od, OdHandler& handler, std::int64_t timeout_ns)
    : self_(self), od_(od), handler_(&handler), timeout_ns_(timeout_ns) {}

std::optional<CanFrame> SdoServer::respond(const SdoServerPdu& pdu) { return makeSdoResponseFrame(self_, pdu); }

std::optional<CanFrame> SdoServer::abort(SdoAddress a, SdoAbortCode code) {
  state_ = State::Idle;
  entry_ = nullptr;
  ++counters_.abortsSent;
  return respond(SdoAbortTransfer{a, toRaw(code)});
}

namespace {

// Bytes an entry can hold: numeric = its type size, string = its maxSize (bounded by the buffer).
std::size_t capacityOf(const OdEntry& e) {
  const std::size_t n = odTypeSize(e.type);
  return n != 0 ? n : std::min(e.maxSize, kSdoMaxObjectSize);
}

// Existence check with the CiA distinction between a missing index and a missing subindex.
tl::expected<const OdEntry*, SdoAbortCode> lookup(std::span<const OdEntry> od, SdoAddress a) {
  if (const OdEntry* e = findOdEntry(od, a)) return e;
  if (odIndexExists(od, a.index)) return tl::unexpected(SdoAbortCode::SubindexDoesNotExist);
  return tl::unexpected(SdoAbortCode::ObjectDoesNotExist);
}

}  // namespace

std::optional<CanFrame> SdoServer::onFrame(const CanFrame& frame, std::int64_t now_ns) {
  if (frame.id != cobId(fc::kSdoRx, self_) || frame.extended || frame.error || frame.rtr) return std::nullopt;
  if (frame.dlc != 8) {
    // CiA 301: SDO frames are always 8 bytes. A short frame cannot be interpreted: ignore and count.
    ++counters_.ignoredFrames;
    return std::nullopt;
  }
  auto pdu = decodeSdoClientPdu(frame.data);
  if (!pdu) {
    const SdoAddress a = state_ != State::Idle
                             ? address_
                             : SdoAddress{static_cast<std::uint16_t>(frame.data[1] | (frame.data[2] << 8)), frame.data[3]};
    return abort(a, SdoAbortCode::InvalidCommand);
  }
  return std::visit(
      [&](const auto& r) -> std::optional<CanFrame> {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, SdoInitiateDownload>) return onInitiateDownload(r, now_ns);
        else if constexpr (std::is_same_v<R, SdoDownloadSegment>) return onDownloadSegment(r, now_ns);
        else if constexpr (std::is_same_v<R, SdoInitiateUpload>) return onInitiateUpload(r, now_ns);
        else if constexpr (std::is_same_v<R, SdoUploadSegmentRequest>) return onUploadSegment(r, now_ns);
        else {
          // Client abort: end the transfer silently (no answer to an abort).
          if (state_ != State::Idle) ++counters_.abortsReceived;
          state_ = State::Idle;
          entry_ = nullptr;
          return std::nullopt;
        }
      },
      *pdu);
}

std::optional<CanFrame> SdoServer::onInitiateDownload(const SdoInitiateDownload& r, std::int64_t now_ns) {
  // A new initiate while busy restarts (CiA 301: the new request supersedes the old transfer).
  state_ = State::Idle;
  auto found = lookup(od_, r.address);
  if (!found) return abort(r.address, found.error());
  const OdEntry& e = **found;
  if (!odWritable(e.access)) return abort(r.address, SdoAbortCode::ReadOnly);
  const std::size_t capacity = capacityOf(e);
  const std::size_t typeSize = odTypeSize(e.type);

  if (r.expedited) {
    std::size_t n = r.sizeIndicated ? r.size : (typeSize != 0 ? typeSize : 4);
    if (typeSize != 0 && n > 4) return abort(r.address, SdoAbortCode::LengthMismatch);  // > 4 cannot be expedited
    if (typeSize != 0 && n > typeSize) return abort(r.address, SdoAbortCode::LengthTooHigh);
    if (typeSize != 0 && n < typeSize) return abort(r.address, SdoAbortCode::LengthTooLow);
    if (n > capacity) return abort(r.address, SdoAbortCode::LengthTooHigh);
    const std::span<const std::uint8_t> value(r.data.data(), n);
    if (auto ok = odCheckWrite(e, value); !ok) return abort(r.address, ok.error());
    if (auto ok = handler_->write(e, value); !ok) return abort(r.address, ok.error());
    ++counters_.completedDownloads;
    return respond(SdoInitiateDownloadResponse{r.address});
  }

  if (r.sizeIndicated) {
    if (r.size > capacity) return abort(r.address, SdoAbortCode::LengthTooHigh);
    if (r.size < typeSize || r.size == 0) return abort(r.address, SdoAbortCode::LengthTooLow);
  }
  state_ = State::Downloading;
  entry_ = &e;
  address_ = r.address;
  toggle_ = false;
  expectedSize_ = r.sizeIndicated ? r.size : 0;
  transferred_ = 0;
  lastActivity_ns_ = now_ns;
  return respond(SdoInitiateDownloadResponse{r.address});
}

std::optional<CanFrame> SdoServer::onDownloadSegment(const SdoDownloadSegment& r, std::int64_t now_ns) {
  if (state_ != State::Downloading || entry_ == nullptr) {
    return abort(state_ == State::Idle ? SdoAddress{} : address_, SdoAbortCode::InvalidCommand);
  }
  if (r.toggle != toggle_) return abort(address_, SdoAbortCode::ToggleBitNotAlternated);
  const std::size_t capacity = capacityOf(*entry_);
  const std::size_t limit = expectedSize_ != 0 ? expectedSize_ : capacity;
  if (transferred_ + r.length > limit) return abort(address_, SdoAbortCode::LengthTooHigh);
  std::copy_n(r.data.begin(), r.length, buffer_.begin() + static_cast<std::ptrdiff_t>(transferred_));
  transferred_ += r.length;
  lastActivity_ns_ = now_ns;
  const bool toggle = toggle_;
  toggle_ = !toggle_;
  if (!r.last) return respond(SdoDownloadSegmentResponse{toggle});

  if (expectedSize_ != 0 && transferred_ < expectedSize_) return abort(address_, SdoAbortCode::LengthTooLow);
  const std::span<const std::uint8_t> value(buffer_.data(), transferred_);
  if (auto ok = odCheckWrite(*entry_, value); !ok) return abort(address_, ok.error());
  if (auto ok = handler_->write(*entry_, value); !ok) return abort(address_, ok.error());
  state_ = State::Idle;
  entry_ = nullptr;
  ++counters_.completedDownloads;
  return respond(SdoDownloadSegmentResponse{toggle});
}

std::optional<CanFrame> SdoServer::onInitiateUpload(const SdoInitiateUpload& r, std::int64_t now_ns) {
  state_ = State::Idle;
  auto found = lookup(od_, r.address);
  if (!found) return abort(r.address, found.error());
  const OdEntry& e = **found;
  if (!odReadable(e.access)) return abort(r.address, SdoAbortCode::WriteOnly);

  std::size_t n = 0;
  if (e.access == OdAccess::Const && e.type == OdType::VisibleString) {
    n = std::min({e.defaultText.size(), capacityOf(e), buffer_.size()});
    std::copy_n(e.defaultText.begin(), n, buffer_.begin());
  } else if (e.access == OdAccess::Const) {
    auto w = odBytesFromRaw(e, e.minRaw, buffer_);
    if (!w) return abort(r.address, w.error());
    n = *w;
  } else {
    auto got = handler_->read(e, std::span<std::uint8_t>(buffer_.data(), buffer_.size()));
    if (!got) return abort(r.address, got.error());
    n = *got;
    const std::size_t typeSize = odTypeSize(e.type);
    // A handler returning a wrong size is an application fault, not the client's.
    if ((typeSize != 0 && n != typeSize) || n > capacityOf(e)) return abort(r.address, SdoAbortCode::GeneralError);
  }

  // Expedited for 1..4 bytes; an empty value (e.g. no TLE yet) goes segmented with size 0 and one empty
  // last segment, because an expedited response cannot say 0 bytes (n = 0 means 4 in CiA 301).
  if (n > 0 && n <= 4) {
    SdoInitiateUploadResponse resp{r.address, true, true, static_cast<std::uint32_t>(n), {}};
    std::copy_n(buffer_.begin(), n, resp.data.begin());
    ++counters_.completedUploads;
    return respond(resp);
  }
  state_ = State::Uploading;
  entry_ = &e;
  address_ = r.address;
  toggle_ = false;
  total_ = n;
  transferred_ = 0;
  lastActivity_ns_ = now_ns;
  return respond(SdoInitiateUploadResponse{r.address, false, true, static_cast<std::uint32_t>(n), {}});
}

std::optional<CanFrame> SdoServer::onUploadSegment(const SdoUploadSegmentRequest& r, std::int64_t now_ns) {
  if (state_ != State::Uploading) {
    return abort(state_ == State::Idle ? SdoAddress{} : address_, SdoAbortCode::InvalidCommand);
  }
  if (r.toggle != toggle_) return abort(address_, SdoAbortCode::ToggleBitNotAlternated);
  SdoUploadSegment seg;
  seg.toggle = toggle_;
  const std::size_t n = std::min<std::size_t>(7, total_ - transferred_);
  seg.length = static_cast<std::uint8_t>(n);
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(transferred_), n, seg.data.begin());
  transferred_ += n;
  seg.last = transferred_ >= total_;
  toggle_ = !toggle_;
  lastActivity_ns_ = now_ns;
  if (seg.last) {
    state_ = State::Idle;
    entry_ = nullptr;
    ++counters_.completedUploads;
  }
  return respond(seg);
}

std::optional<CanFrame> SdoServer::poll(std::int64_t now_ns) {
  if (state_ == State::Idle) return std::nullopt;
  if (now_ns - lastActivity_ns_ <= timeout_ns_) return std::nullopt;
  ++counters_.timeouts;
  return abort(address_, SdoAbortCode::Timeout);
}

}  // namespace adcs::protocol
