#pragma once
// Small helpers shared by the transports' sources (not installed).
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <string>

namespace adcs::protocol::transport::detail {

inline std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// CLOCK_MONOTONIC deadline `timeout` from now, saturating (receive(nanoseconds::max()) waits "forever").
inline std::int64_t deadlineAfter(std::int64_t timeout_ns) {
  constexpr std::int64_t kMaxWait_ns = std::int64_t{1} << 60;  // ~36 years
  if (timeout_ns > kMaxWait_ns) timeout_ns = kMaxWait_ns;
  return monotonicNs() + timeout_ns;
}

inline std::string errnoText(int err) { return std::string(std::strerror(err)); }

// Waits (ppoll, nanosecond timeout) until fd is readable or remaining_ns passed; <0 with errno on error.
int waitReadable(int fd, std::int64_t remaining_ns);

// Sleeps for the send back-off (nanosleep restarts on EINTR).
void sleepNs(std::int64_t ns);

}  // namespace adcs::protocol::transport::detail
