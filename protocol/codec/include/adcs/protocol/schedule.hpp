#pragma once
// The ICD's transmission schedule and its worst-case bus load (docs/icd.md "Bus load").
//
// Worst-case frame length of a classic CAN 2.0A data frame with n data bytes, bit stuffing included,
// interframe space included (Davis, Burns, Bril, Lukkien 2007, "Controller Area Network (CAN)
// schedulability analysis: refuted, revisited and revised", eq. (2) with g = 34):
//   bits(n) = 8n + 47 + floor((34 + 8n - 1) / 4)        e.g. 135 bits for n = 8, 65 bits for n = 1.
#include <cstdint>
#include <span>
#include <string_view>

namespace adcs::protocol {

struct ScheduledFrame {
  std::uint32_t cobId = 0;
  std::string_view name;
  std::uint8_t dlc = 0;
  double rate_Hz = 0.0;
  bool sporadic = false;  // allowance for event-driven traffic (EMCY, SDO), not a cyclic frame
};

constexpr std::uint32_t worstCaseFrameBits(std::uint8_t dlc) {
  return 8u * dlc + 47u + (34u + 8u * dlc - 1u) / 4u;
}
constexpr std::uint32_t nominalFrameBits(std::uint8_t dlc) { return 8u * dlc + 47u; }  // no stuffing

// Cyclic frames of the schedule plus the sporadic allowances (marked).
std::span<const ScheduledFrame> icdSchedule();

struct BusLoad {
  double bitsPerSecond = 0.0;  // worst-case stuffed
  double fraction = 0.0;       // of the bitrate
};
BusLoad busLoad(std::span<const ScheduledFrame> schedule, double bitrate_bps, bool includeSporadic);

}  // namespace adcs::protocol
