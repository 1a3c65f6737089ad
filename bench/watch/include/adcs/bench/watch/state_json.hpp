#pragma once
// The watch state as JSON (nlohmann-json), the one format of the page's WebSocket messages and of the
// /api/state endpoint for scripts (docs/bench.md "watch" lists every member). SI units with unit
// suffixes, except the chart rows (display units, named by their columns).
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "adcs/bench/watch/bus_state.hpp"
#include "adcs/bench/watch/truth_follower.hpp"

namespace adcs::bench::watch {

struct SourceInfo {
  std::string uri;        // "socketcan:vcan0", "udp:47400", "replay:runs/r1/bus.log"
  std::string kind;       // "live" or "replay"
  double speed = 1.0;     // replay speed factor
  bool ended = false;     // replay reached the end of the log / the watch is stopping
  std::uint64_t receiverDrops = 0;  // frames the transport lost before we read them
  std::uint64_t receiveErrors = 0;
  double replayProgress = 0.0;      // 0..1 of the log's time span
};

struct ClientInfo {
  std::uint64_t connected = 0;
  std::uint64_t servedTotal = 0;
  std::uint64_t droppedMessages = 0;  // updates replaced by a newer one before a slow client took them
  bool commandsEnabled = false;
};

nlohmann::json stateJson(BusState& state, const TruthFollower* truth, const SourceInfo& source,
                         const ClientInfo& clients, std::int64_t now_ns);

}  // namespace adcs::bench::watch
