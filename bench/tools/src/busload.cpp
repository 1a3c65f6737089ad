#include "adcs/bench/tools/busload.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "adcs/bench/json_writer.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/schedule.hpp"

namespace adcs::bench::tools {
namespace {
std::uint8_t dataBytes(const protocol::CanFrame& f) { return f.rtr ? 0 : std::min<std::uint8_t>(f.dlc, 8); }

void pushBits(std::vector<std::uint8_t>& bits, std::uint32_t value, int count) {
  for (int i = count - 1; i >= 0; --i) bits.push_back(static_cast<std::uint8_t>((value >> i) & 1u));
}
}  // namespace

std::uint32_t nominalBits(const protocol::CanFrame& f) {
  return (f.extended ? 67u : 47u) + 8u * dataBytes(f);
}

std::uint32_t worstCaseBits(const protocol::CanFrame& f) {
  const std::uint8_t n = dataBytes(f);
  if (!f.extended) return protocol::worstCaseFrameBits(n);
  // Davis et al. 2007 eq. (2) with g = 54 stuffable header bits for a 29-bit identifier.
  return 8u * n + 67u + (54u + 8u * n - 1u) / 4u;
}

std::uint16_t crc15(const std::vector<std::uint8_t>& bits) {
  std::uint16_t crc = 0;
  for (const std::uint8_t b : bits) {
    const bool next = ((crc >> 14) & 1u) != (b & 1u);
    crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFFu);
    if (next) crc ^= 0x4599u;
  }
  return crc;
}

std::uint32_t exactBits(const protocol::CanFrame& f) {
  // The stuffed part of a data/remote frame: SOF, arbitration, control, data, CRC (ISO 11898-1).
  std::vector<std::uint8_t> bits;
  bits.push_back(0);  // SOF (dominant)
  const std::uint8_t n = dataBytes(f);
  const std::uint32_t dlcField = std::min<std::uint32_t>(f.dlc, 15u);
  if (!f.extended) {
    pushBits(bits, f.id & 0x7FFu, 11);
    bits.push_back(f.rtr ? 1 : 0);  // RTR
    bits.push_back(0);              // IDE
    bits.push_back(0);              // r0
  } else {
    pushBits(bits, (f.id >> 18) & 0x7FFu, 11);
    bits.push_back(1);  // SRR (recessive)
    bits.push_back(1);  // IDE
    pushBits(bits, f.id & 0x3FFFFu, 18);
    bits.push_back(f.rtr ? 1 : 0);
    bits.push_back(0);  // r1
    bits.push_back(0);  // r0
  }
  pushBits(bits, dlcField, 4);
  for (std::uint8_t i = 0; i < n; ++i) pushBits(bits, f.data[i], 8);
  pushBits(bits, crc15(bits), 15);
  std::uint32_t stuffed = 0;
  int run = 0;
  std::uint8_t last = 2;
  for (const std::uint8_t b : bits) {
    if (b == last) {
      ++run;
    } else {
      last = b;
      run = 1;
    }
    if (run == 5) {  // a stuff bit of the opposite level follows and starts the next run
      ++stuffed;
      last = static_cast<std::uint8_t>(1 - b);
      run = 1;
    }
  }
  return static_cast<std::uint32_t>(bits.size()) + stuffed + 1u /* CRC delimiter */ + 2u /* ACK slot, delimiter */ +
         7u /* EOF */ + 3u /* IFS */;
}

void BusLoadMeter::add(const protocol::CanFrame& f, std::int64_t timestamp_ns) {
  if (frames_ == 0 && errorFrames_ == 0) first_ns_ = timestamp_ns;
  first_ns_ = std::min(first_ns_, timestamp_ns);
  last_ns_ = std::max(last_ns_, timestamp_ns);
  if (f.error) {
    ++errorFrames_;
    return;
  }
  ++frames_;
  auto& a = acc_[static_cast<std::uint64_t>(f.id) | (static_cast<std::uint64_t>(f.extended) << 32)];
  ++a.frames;
  a.maxDlc = std::max(a.maxDlc, f.dlc);
  a.nominal += nominalBits(f);
  a.exact += exactBits(f);
  a.worst += worstCaseBits(f);
}

BusLoadReport BusLoadMeter::report(double bitrate_bps, double duration_s) const {
  BusLoadReport r;
  r.bitrate_bps = bitrate_bps;
  r.duration_s = duration_s > 0.0 ? duration_s : static_cast<double>(last_ns_ - first_ns_) * 1e-9;
  r.frames = frames_;
  r.errorFrames = errorFrames_;
  const double T = r.duration_s > 0.0 ? r.duration_s : 1.0;
  for (const auto& [key, a] : acc_) {
    IdLoad l;
    l.id = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    l.extended = (key >> 32) != 0;
    if (!l.extended) l.name = std::string(protocol::messageName(l.id));
    l.frames = a.frames;
    l.maxDlc = a.maxDlc;
    l.rate_Hz = static_cast<double>(a.frames) / T;
    l.nominalBits_s = a.nominal / T;
    l.exactBits_s = a.exact / T;
    l.worstBits_s = a.worst / T;
    l.worstLoad = bitrate_bps > 0.0 ? l.worstBits_s / bitrate_bps : 0.0;
    r.nominalLoad += l.nominalBits_s;
    r.exactLoad += l.exactBits_s;
    r.worstLoad += l.worstBits_s;
    r.ids.push_back(l);
  }
  if (bitrate_bps > 0.0) {
    r.nominalLoad /= bitrate_bps;
    r.exactLoad /= bitrate_bps;
    r.worstLoad /= bitrate_bps;
  }
  return r;
}

std::string formatBusLoad(const BusLoadReport& r) {
  std::string out = fmt::format("busload: {} frames in {:.3f} s at {:.0f} bit/s ({} error frames not counted)\n",
                                r.frames, r.duration_s, r.bitrate_bps, r.errorFrames);
  out += fmt::format("{:>8}  {:<20} {:>9} {:>10} {:>3} {:>11} {:>11} {:>11} {:>8}\n", "id", "message", "frames",
                     "rate_Hz", "dlc", "nom_bit/s", "exact_bit/s", "worst_bit/s", "worst_%");
  for (const auto& l : r.ids) {
    out += fmt::format("{:>8}  {:<20} {:>9} {:>10.3f} {:>3} {:>11.1f} {:>11.1f} {:>11.1f} {:>8.3f}\n",
                       l.extended ? fmt::format("{:08X}", l.id) : fmt::format("{:03X}", l.id),
                       l.name.empty() ? "(not in ICD)" : l.name, l.frames, l.rate_Hz, l.maxDlc, l.nominalBits_s,
                       l.exactBits_s, l.worstBits_s, 100.0 * l.worstLoad);
  }
  out += fmt::format("total load: nominal {:.3f} %, exact stuffing {:.3f} %, worst-case stuffing {:.3f} %\n",
                     100.0 * r.nominalLoad, 100.0 * r.exactLoad, 100.0 * r.worstLoad);
  return out;
}

std::string busLoadJson(const BusLoadReport& r) {
  Json out{{"duration_s", r.duration_s},   {"bitrate_bps", r.bitrate_bps}, {"frames", r.frames},
           {"error_frames", r.errorFrames}, {"load_nominal", r.nominalLoad}, {"load_exact", r.exactLoad},
           {"load_worst", r.worstLoad},     {"ids", Json::array()}};
  for (const auto& l : r.ids) {
    out["ids"].push_back(Json{{"id", l.id},
                              {"extended", l.extended},
                              {"name", l.name},
                              {"frames", l.frames},
                              {"dlc", l.maxDlc},
                              {"rate_hz", l.rate_Hz},
                              {"nominal_bps", l.nominalBits_s},
                              {"exact_bps", l.exactBits_s},
                              {"worst_bps", l.worstBits_s},
                              {"load_worst", l.worstLoad}});
  }
  return dumpJson(out) + "\n";
}

}  // namespace adcs::bench::tools
