#pragma once
// SDO server state machine (used by adcs-fsw for the ADCS object dictionary). Pure: time is a value
// passed in (ns, any monotonic epoch), no clocks, no allocation (fixed kSdoMaxObjectSize buffer).
//
// Per request it checks, in this order: command specifier, (for a new transfer) object/subindex
// existence, access, declared size against the entry; during a segmented transfer the toggle bit and
// the running size (more bytes than declared or than the entry holds -> LengthTooHigh; fewer at the
// last segment -> LengthTooLow); on completion odCheckWrite (range, TLE validator) and only then
// OdHandler::write. Every failure is answered with an abort frame and ends the transfer.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo.hpp"

namespace adcs::protocol {

struct SdoServerCounters {
  std::uint32_t completedDownloads = 0;
  std::uint32_t completedUploads = 0;
  std::uint32_t abortsSent = 0;      // includes timeouts
  std::uint32_t abortsReceived = 0;  // client aborted
  std::uint32_t timeouts = 0;
  std::uint32_t ignoredFrames = 0;   // not for this server, or wrong DLC/flags
  friend bool operator==(const SdoServerCounters&, const SdoServerCounters&) = default;
};

class SdoServer {
 public:
  SdoServer(NodeId self, std::span<const OdEntry> od, OdHandler& handler,
            std::int64_t timeout_ns = kSdoDefaultTimeout_ns);

  // Feed any received frame. Returns the response to send, if the frame was an SDO request for us.
  std::optional<CanFrame> onFrame(const CanFrame& frame, std::int64_t now_ns);
  // Call periodically: when a segmented transfer has been idle longer than the timeout, it is aborted
  // (abort 0x05040000 returned to send).
  std::optional<CanFrame> poll(std::int64_t now_ns);

  bool busy() const { return state_ != State::Idle; }
  const SdoServerCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { Idle, Downloading, Uploading };
  std::optional<CanFrame> abort(SdoAddress a, SdoAbortCode code);
  std::optional<CanFrame> respond(const SdoServerPdu& pdu);
  std::optional<CanFrame> onInitiateDownload(const SdoInitiateDownload& r, std::int64_t now_ns);
  std::optional<CanFrame> onDownloadSegment(const SdoDownloadSegment& r, std::int64_t now_ns);
  std::optional<CanFrame> onInitiateUpload(const SdoInitiateUpload& r, std::int64_t now_ns);
  std::optional<CanFrame> onUploadSegment(const SdoUploadSegmentRequest& r, std::int64_t now_ns);

  NodeId self_;
  std::span<const OdEntry> od_;
  OdHandler* handler_;
  std::int64_t timeout_ns_;
  State state_ = State::Idle;
  const OdEntry* entry_ = nullptr;
  SdoAddress address_{};
  bool toggle_ = false;
  std::size_t expectedSize_ = 0;  // download: declared size (0 = not indicated)
  std::size_t transferred_ = 0;
  std::size_t total_ = 0;         // upload: bytes to send
  std::int64_t lastActivity_ns_ = 0;
  std::array<std::uint8_t, kSdoMaxObjectSize> buffer_{};
  SdoServerCounters counters_{};
};

}  // namespace adcs::protocol
