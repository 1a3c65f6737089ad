#pragma once
// Bus load of a recorded or live stream of frames (`adcs-bench busload`), per COB-ID and in total.
//
// Frame lengths in bits, classic CAN, interframe space (3 bits) included:
//  - nominal: no stuff bits, 47 + 8n (11-bit ID) / 67 + 8n (29-bit ID)
//  - worst case: every possible stuff bit, protocol::worstCaseFrameBits (Davis, Burns, Bril, Lukkien 2007,
//    eq. (2)): 55 + 10n for an 11-bit ID, and with g = 54 for a 29-bit ID, 80 + 10n; can-utils canbusload's
//    default estimate gives the same numbers;
//  - exact: the frame's real bit stream (SOF .. CRC, CRC-15 of ISO 11898-1) with its stuff bits counted
//    (a sixth bit after five equal ones, stuff bits themselves counting towards the next run), as
//    canbusload -e does.
// Rates use the capture duration T (last minus first timestamp of a log, or the live capture time):
// rate = frames / T, load = sum(bits) / (T * bitrate).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "adcs/protocol/can_frame.hpp"

namespace adcs::bench::tools {

std::uint32_t nominalBits(const protocol::CanFrame& f);
std::uint32_t worstCaseBits(const protocol::CanFrame& f);
std::uint32_t exactBits(const protocol::CanFrame& f);
// CRC-15 (polynomial 0x4599, initial 0) over `bits` (MSB-first values 0/1), ISO 11898-1.
std::uint16_t crc15(const std::vector<std::uint8_t>& bits);

struct IdLoad {
  std::uint32_t id = 0;
  bool extended = false;
  std::string name;        // ICD message name, empty for IDs outside the ICD
  std::uint64_t frames = 0;
  std::uint8_t maxDlc = 0;
  double rate_Hz = 0.0;
  double nominalBits_s = 0.0;
  double exactBits_s = 0.0;
  double worstBits_s = 0.0;
  double worstLoad = 0.0;  // fraction of the bitrate
};

struct BusLoadReport {
  double duration_s = 0.0;
  double bitrate_bps = 0.0;
  std::uint64_t frames = 0;
  std::uint64_t errorFrames = 0;  // not counted in the load (their length is not known from the log)
  std::vector<IdLoad> ids;        // sorted by ID (the arbitration priority)
  double nominalLoad = 0.0;
  double exactLoad = 0.0;
  double worstLoad = 0.0;
};

class BusLoadMeter {
 public:
  void add(const protocol::CanFrame& f, std::int64_t timestamp_ns);
  // duration_s <= 0: the span of the timestamps seen.
  BusLoadReport report(double bitrate_bps, double duration_s = 0.0) const;

 private:
  struct Acc {
    std::uint64_t frames = 0;
    std::uint8_t maxDlc = 0;
    double nominal = 0.0;
    double exact = 0.0;
    double worst = 0.0;
  };
  std::map<std::uint64_t, Acc> acc_;  // key: id | extended << 32
  std::uint64_t frames_ = 0;
  std::uint64_t errorFrames_ = 0;
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
};

std::string formatBusLoad(const BusLoadReport& r);
std::string busLoadJson(const BusLoadReport& r);

}  // namespace adcs::bench::tools
