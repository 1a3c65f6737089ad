#pragma once
// `adcs-bench timing`: the bus's timing from receive timestamps (kernel SO_TIMESTAMPNS on SocketCAN, the
// recorded timestamps of a bus.log):
//  - SYNC lateness against the absolute schedule: s_k - (s_ref + k T), k from the unwrapped SYNC counter,
//    s_ref chosen so that the earliest SYNC has lateness 0 (the receive clock is CLOCK_REALTIME, the
//    plant's schedule CLOCK_MONOTONIC: only their constant offset is unknown, and the minimum is its best
//    estimate); and the period error (s_k - s_{k-1}) - T;
//  - the flight software's response latency: SYNC k received -> the magnetorquer RPDO 0x213 echoing k;
//    a miss when it is later than the deadline or absent before the next SYNC;
//  - the sensor burst: SYNC k -> the last sensor frame of cycle k (0x191 0x291 0x391 0x192 0x292 0x392);
//  - per-ID period jitter: interval minus the ID's median interval;
//  - SYNC counter faults: missing (skipped counters), repeated, out of order (stale counters).
// Each series: min/p50/p99/p99.9/max and a histogram with 1 us bins.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "adcs/protocol/transport/bus.hpp"

namespace adcs::bench::tools {

struct SeriesStats {
  std::size_t n = 0;
  double min_us = 0.0, p50_us = 0.0, p99_us = 0.0, p999_us = 0.0, max_us = 0.0, mean_us = 0.0;
  std::map<std::int64_t, std::uint64_t> histogram_1us;  // bin floor(value / 1 us) -> count
};
SeriesStats seriesStats(const std::vector<double>& values_us);

struct TimingOptions {
  double period_s = 0.1;     // the ICD control period (protocol::kControlPeriod_ns)
  double deadline_s = 0.05;  // response deadline after SYNC ([bus] sensor_deadline_s of the scenarios)
};

struct TimingReport {
  std::uint64_t frames = 0;
  std::uint64_t syncs = 0;
  std::uint64_t syncMissing = 0;      // counters skipped
  std::uint64_t syncRepeated = 0;
  std::uint64_t syncOutOfOrder = 0;   // stale counters (backwards)
  std::uint64_t responses = 0;
  std::uint64_t responseMissing = 0;  // SYNCs with no 0x213 echoing them before the next SYNC
  std::uint64_t responseLate = 0;     // later than the deadline
  std::uint64_t responseStale = 0;    // 0x213 echoing another cycle's counter
  SeriesStats syncLateness;
  SeriesStats syncPeriodError;
  SeriesStats responseLatency;
  SeriesStats sensorBurst;
  std::map<std::uint32_t, SeriesStats> jitterById;
};

TimingReport analyseTiming(const std::vector<protocol::transport::ReceivedFrame>& frames, const TimingOptions& o);

std::string formatTiming(const TimingReport& r, const std::string& environment);
std::string timingJson(const TimingReport& r, const std::string& environmentJson);
// Kernel, CPU, scheduler policy, load: as text lines and as a JSON object.
std::string environmentText();
std::string environmentJson();

}  // namespace adcs::bench::tools
