#pragma once
// bus.log writer: every frame the plant daemon sends and receives, in `candump -L` format (replayable
// with canplayer). Buffered; flush() on SIGINT/SIGTERM and at the end. In lock-step and scaled runs the
// timestamp is the frame's bus time as UTC (scenario epoch + sim time of the cycle), so two runs of the
// same scenario give identical logs; in real time it is the wall clock (CLOCK_REALTIME).
#include <cstdint>
#include <cstdio>
#include <string>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::daemon {

class BusLogWriter {
 public:
  BusLogWriter() = default;
  BusLogWriter(const BusLogWriter&) = delete;
  BusLogWriter& operator=(const BusLogWriter&) = delete;
  ~BusLogWriter() { close(); }

  tl::expected<void, std::string> open(const std::string& path, std::string iface);
  void write(const protocol::CanFrame& f, std::int64_t timestampUnix_ns);
  void flush();
  void close();
  bool isOpen() const { return file_ != nullptr; }
  std::uint64_t frames() const { return frames_; }

 private:
  std::FILE* file_ = nullptr;
  std::string iface_;
  std::uint64_t frames_ = 0;
};

}  // namespace adcs::daemon
