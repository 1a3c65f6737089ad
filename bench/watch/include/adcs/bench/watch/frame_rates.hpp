#pragma once
// Frames per COB-ID against the ICD schedule (docs/icd.md "Schedule", protocol::icdSchedule): counts,
// rates in bus time and in wall time, worst-case bus load, decode errors. Pure: time comes in as values.
//
// Two rates, because a lock-step run is ~1000x faster than real time: `rate_Hz` counts frames per
// second of bus time (SYNC periods x 100 ms over the last `kBusWindowCycles` cycles), which is what the
// schedule specifies and what the load at the real bit rate follows in any pacing; `wallRate_Hz` counts
// frames per wall second (what this host's bus carried) between the last two snapshots a second apart.
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::bench::watch {

struct IdRates {
  std::uint32_t key = 0;       // 11-bit COB-ID; extended ids | 0x8000'0000; error frames kErrorKey
  std::string name;            // ICD message name, "unknown", "error frame", "extended"
  std::uint64_t frames = 0;
  std::uint64_t decodeErrors = 0;
  double rate_Hz = 0.0;        // per second of bus time
  double wallRate_Hz = 0.0;    // per second of wall time
  double schedule_Hz = 0.0;    // the ICD's rate (0: not in the schedule)
  bool sporadic = false;       // EMCY / SDO allowance rather than a cyclic frame
  double load = 0.0;           // rate_Hz x worst-case bits / bitrate
  std::uint8_t dlc = 0;        // of the last frame
};

class FrameRates {
 public:
  static constexpr std::uint32_t kErrorKey = 0xFFFF'FFFFu;
  static constexpr std::size_t kBusWindowCycles = 100;  // 10 s of bus time: a 1 Hz frame counts ~10 times

  FrameRates();
  static std::uint32_t keyOf(const protocol::CanFrame& f);

  void onFrame(const protocol::CanFrame& f, bool decodeError);
  // A SYNC opened a new cycle (`cycles` SYNC periods since the first SYNC, lost SYNCs included).
  void onCycle(std::uint64_t cycles);
  // Rates as of wall time now_ns (CLOCK_REALTIME of the frames' timestamps, or the replay clock).
  std::vector<IdRates> rates(std::int64_t now_ns, double bitrate_bps);
  std::uint64_t frames() const { return total_; }
  std::uint64_t decodeErrors() const { return decodeErrors_; }

 private:
  struct Entry {
    IdRates r;
    std::uint64_t lastWallCount = 0;
  };
  std::size_t indexOf(const protocol::CanFrame& f);

  std::vector<Entry> entries_;                         // schedule entries first, then as seen
  std::unordered_map<std::uint32_t, std::size_t> index_;
  // Per-ID frame counts at the start of each of the last kBusWindowCycles cycles (ring).
  std::vector<std::vector<std::uint64_t>> cycleCounts_;
  std::vector<std::uint64_t> cycleAt_;                 // the cycle number of each ring slot
  std::uint64_t cycle_ = 0;
  bool haveCycle_ = false;
  std::int64_t lastWall_ns_ = 0;
  std::int64_t wallSample_ns_ = 0;
  std::uint64_t total_ = 0;
  std::uint64_t decodeErrors_ = 0;
};

}  // namespace adcs::bench::watch
