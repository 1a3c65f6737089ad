#pragma once
// candump -L log files (bus.log of a run): one frame per line, "(SEC.USEC) IFACE FRAME", FRAME as
// can-utils lib.c prints it: 3 hex digits for a standard id, 8 for an extended one, '#', data as
// uppercase hex pairs; "R" (and an optional DLC digit) after '#' for RTR; error frames with the 8-digit
// id including CAN_ERR_FLAG (0x20000000) and 8 data bytes; "_X" after data for a DLC 9..15 on 8 bytes.
// Readable by canplayer, candump-compatible tools and python-can's CanutilsLogReader.
// Timestamps are integer CLOCK_REALTIME nanoseconds (written with microsecond resolution as candump does).
#include <cstdint>
#include <cstdio>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::protocol::transport {

struct LogRecord {
  std::int64_t timestamp_ns = 0;
  std::string interface;
  CanFrame frame;
};

enum class LogErrc : std::uint8_t { Empty, BadTimestamp, BadInterface, BadId, BadData, CanFdNotSupported };
struct LogError {
  LogErrc code;
  std::size_t lineNumber = 0;  // 1-based, 0 when parsing a single line
  std::string message;
};

// "123#DEADBEEF", "12345678#00", "123#R", "123#R4", "20000004#0004000000000000", "123#1122334455667788_C".
std::string formatFrame(const CanFrame& frame);
std::string formatLogLine(const LogRecord& record);  // no trailing newline
tl::expected<CanFrame, LogError> parseFrame(std::string_view text);
// Accepts trailing fields after the frame (newer candump/python-can write " R"/" T" for rx/tx).
tl::expected<LogRecord, LogError> parseLogLine(std::string_view line);

class CandumpLogWriter {
 public:
  explicit CandumpLogWriter(std::ostream& out) : out_(&out) {}
  void write(const LogRecord& record);
  void write(std::int64_t timestamp_ns, std::string_view interface, const CanFrame& frame);
  std::uint64_t written() const { return written_; }

 private:
  std::ostream* out_;
  std::uint64_t written_ = 0;
};

class CandumpLogReader {
 public:
  explicit CandumpLogReader(std::istream& in) : in_(&in) {}
  // The next record; nullopt at end of input; a LogError for a bad line (reading may go on after it).
  // Blank lines and lines starting with '#' are skipped.
  std::optional<tl::expected<LogRecord, LogError>> next();

 private:
  std::istream* in_;
  std::size_t line_ = 0;
};

}  // namespace adcs::protocol::transport
