#pragma once
// Where the watch's frames come from:
//  - a live bus, listen-only: LiveSource opens the URI (socketcan:IFACE, udp:PORT; protocol/transport)
//    and never sends a CAN frame (it has no send path). On the UDP fallback it takes a free slot of the
//    block like any node, whose HELLO/BYE datagrams are the transport's own, not CAN frames.
//  - a recorded bus.log (candump -L) replayed at `speed` times its recorded pace (0: as fast as it reads);
//    a line that does not parse is reported (takeUnreadable) and skipped.
// Both give frames with their timestamps (CLOCK_REALTIME ns, the recording's for a replay) and the clock
// ages are measured against (now: the real clock, or the replay position in the recording's time).
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/bench/watch/state_json.hpp"
#include "adcs/protocol/transport/bus.hpp"
#include "adcs/protocol/transport/candump_log.hpp"

namespace adcs::bench::watch {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame within `timeout`; nullopt when none came (or the replay has ended).
  virtual std::optional<protocol::transport::ReceivedFrame> next(std::chrono::nanoseconds timeout) = 0;
  virtual std::int64_t now_ns() const = 0;
  virtual SourceInfo info() const = 0;
  // Lines of a recording that did not parse, since the last call.
  virtual std::vector<std::string> takeUnreadable() { return {}; }
};

// receiveBuffer_B: SO_RCVBUF request (the kernel caps it at net.core.rmem_max): a listener descheduled for a
// moment on a loaded host must not lose frames (lock-step runs carry ~10^5 frames/s).
tl::expected<std::unique_ptr<FrameSource>, std::string> openLiveSource(const std::string& uri, int receiveBuffer_B);
tl::expected<std::unique_ptr<FrameSource>, std::string> openReplaySource(const std::string& path, double speed);

}  // namespace adcs::bench::watch
