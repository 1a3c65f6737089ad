#pragma once
// Reading a run directory back as a black box (issue 6): truth.csv (the plant's truth) and bus.log
// (candump -L, every frame of the run). From the bus the bench takes what the flight software reported:
// the estimated q_BI (0x190, associated with the rate frame 0x290 that follows it in the same cycle,
// docs/icd.md "Cycle association") and the mode; the time of a frame is its cycle's bus time
// (number of SYNCs before it x control period), so the result does not depend on wall-clock timestamps.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/bench/metrics.hpp"

namespace adcs::bench {

tl::expected<std::vector<TruthSample>, std::string> readTruthCsv(const std::string& path);

struct BusLogSummary {
  std::vector<EstimateSample> estimates;
  std::vector<ModeSample> modes;  // one entry per change
  std::uint64_t frames = 0;
  std::uint64_t syncs = 0;
  std::uint64_t decodeErrors = 0;
  std::uint64_t emcy = 0;
  std::map<std::string, std::uint64_t> perMessage;  // message name -> count
  std::vector<std::string> payloads;                // "ID#HEX" of every frame, when asked
};

tl::expected<BusLogSummary, std::string> readBusLog(const std::string& path, double period_s, bool keepPayloads);

}  // namespace adcs::bench
