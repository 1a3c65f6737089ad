#pragma once
// SDO client state machine (used by the OBC command tool in bench/ and by tests). Pure: time is a
// value passed in, no clocks. One transfer at a time.
//
// Usage: f = startDownload(addr, bytes, now) -> send f; for every frame received call onFrame(frame,
// now) and send step.toSend when present, until step.state is Completed or Aborted; call poll(now)
// periodically so a silent server ends in Aborted(Timeout) (and an abort frame to send).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/sdo.hpp"

namespace adcs::protocol {

enum class SdoTransferState : std::uint8_t { Idle, InProgress, Completed, Aborted };

struct SdoClientStep {
  SdoTransferState state = SdoTransferState::Idle;
  std::optional<CanFrame> toSend;         // next request or our abort frame
  std::optional<std::uint32_t> abortCode; // set when Aborted
  bool abortedByServer = false;           // the server sent the abort (else we did)
};

enum class SdoClientErrc : std::uint8_t { Busy, EmptyData, TooLarge };

class SdoClient {
 public:
  explicit SdoClient(NodeId server, std::int64_t timeout_ns = kSdoDefaultTimeout_ns);

  // Expedited when bytes.size() <= 4, segmented (size indicated) otherwise.
  tl::expected<CanFrame, SdoClientErrc> startDownload(SdoAddress a, std::span<const std::uint8_t> bytes,
                                                      std::int64_t now_ns);
  tl::expected<CanFrame, SdoClientErrc> startUpload(SdoAddress a, std::int64_t now_ns);

  // Frames not on 0x580+server are ignored (state unchanged, nothing to send).
  SdoClientStep onFrame(const CanFrame& frame, std::int64_t now_ns);
  SdoClientStep poll(std::int64_t now_ns);
  // Abort the running transfer locally (returns the abort frame to send).
  std::optional<CanFrame> cancel(SdoAbortCode code = SdoAbortCode::GeneralError);

  SdoTransferState state() const { return state_; }
  bool busy() const { return state_ == SdoTransferState::InProgress; }
  // The uploaded bytes after a Completed upload.
  std::span<const std::uint8_t> uploadedData() const { return {buffer_.data(), received_}; }

 private:
  enum class Op : std::uint8_t { None, Download, Upload };
  SdoClientStep fail(std::uint32_t code, bool byServer, bool sendAbort);
  SdoClientStep sendNextDownloadSegment();

  NodeId server_;
  std::int64_t timeout_ns_;
  SdoTransferState state_ = SdoTransferState::Idle;
  Op op_ = Op::None;
  SdoAddress address_{};
  bool toggle_ = false;
  bool initiated_ = false;       // initiate response received
  bool lastSegmentSent_ = false;
  std::size_t total_ = 0;        // download: bytes to send; upload: declared size (0 = not indicated)
  std::size_t sent_ = 0;
  std::size_t received_ = 0;
  bool uploadSizeIndicated_ = false;
  std::int64_t lastActivity_ns_ = 0;
  std::array<std::uint8_t, kSdoMaxObjectSize> buffer_{};
};

}  // namespace adcs::protocol
