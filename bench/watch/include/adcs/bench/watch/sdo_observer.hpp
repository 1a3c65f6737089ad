#pragma once
// OBC commands as they pass on the bus: SDO requests to the ADCS (0x610) paired with its responses
// (0x590), decoded with protocol/sdo.hpp and named by the object dictionary (docs/icd.md). A listener
// sees every command, whoever sent it (the plant's OBC script, adcs-obc, this page): mode requests
// (OD 0x2000), attitude profiles (0x2010), TLE uploads, reads. Bounded history.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/sdo.hpp"

namespace adcs::bench::watch {

struct SdoRecord {
  std::int64_t t_ns = 0;
  double busTime_s = 0.0;
  std::string kind;    // "write", "read", "segmented write", "abort"
  protocol::SdoAddress address;
  std::string entry;   // OD name, or "0xIIII:SS"
  std::optional<double> value;  // physical value of an expedited numeric write / read answer
  std::string unit;
  std::string result = "pending";  // "accepted", "aborted 0x...: text", "pending"
};

struct ProfileChange {
  double busTime_s = 0.0;
  std::string what;  // "profile 2 (N-01 nadir)", "profile applied", "mode request nominal"
};

class SdoObserver {
 public:
  static constexpr std::size_t kHistory = 100;
  void onRequest(const protocol::SdoRequest& r, std::int64_t t_ns, double busTime_s);
  void onResponse(const protocol::SdoResponse& r, std::int64_t t_ns, double busTime_s);
  const std::deque<SdoRecord>& history() const { return history_; }
  const std::deque<ProfileChange>& commandTimeline() const { return timeline_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t malformed() const { return malformed_; }

 private:
  void accepted(const SdoRecord& r);
  std::deque<SdoRecord> history_;
  std::deque<ProfileChange> timeline_;
  std::optional<std::size_t> open_;  // index in history_ of the transfer awaiting its answer
  std::uint64_t requests_ = 0;
  std::uint64_t malformed_ = 0;
};

}  // namespace adcs::bench::watch
