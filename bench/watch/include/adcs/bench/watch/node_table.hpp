#pragma once
// The node table of the watch page: per ICD node its NMT state (from its heartbeat, CiA 301 0x700+id),
// heartbeat count and age, EMCY count and last EMCY, error register; plus a bounded EMCY history and
// the NMT commands seen on 0x000. Pure: times are values.
//
// Alive: a heartbeat within `heartbeatTimeout_s` both of bus time and of wall time (default 3 s, the
// scenario default `[bus] heartbeat_timeout_s` the flight software consumes heartbeats with,
// docs/running.md; three producer periods of OD 0x1017 = 1000 ms).
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "adcs/protocol/messages.hpp"

namespace adcs::bench::watch {

struct EmcyRecord {
  std::int64_t t_ns = 0;      // receive time (wall)
  double busTime_s = 0.0;
  protocol::NodeId node = protocol::NodeId::Adcs;
  std::uint16_t code = 0;
  std::uint8_t errorRegister = 0;
  std::uint8_t faultCode = 0;  // manufacturer byte 3
  std::string codeText, registerText, faultText;
};

struct NodeRow {
  protocol::NodeId node = protocol::NodeId::Adcs;
  std::string name;
  std::optional<protocol::NmtState> nmtState;
  std::uint64_t heartbeats = 0;
  std::optional<double> heartbeatAge_s;     // wall
  std::optional<double> heartbeatBusAge_s;  // bus time since the last heartbeat
  bool alive = false;
  std::uint64_t emcys = 0;
  std::optional<EmcyRecord> lastEmcy;
  std::uint8_t errorRegister = 0;  // as the last EMCY reported it
};

struct NmtRecord {
  std::int64_t t_ns = 0;
  double busTime_s = 0.0;
  protocol::NmtCommand command;
};

std::string_view nmtStateName(protocol::NmtState s);
std::string_view nmtCommandName(protocol::NmtCommandSpecifier c);

class NodeTable {
 public:
  static constexpr std::size_t kHistory = 100;
  explicit NodeTable(double heartbeatTimeout_s = 3.0) : timeout_s_(heartbeatTimeout_s) {}

  void onHeartbeat(const protocol::Heartbeat& h, std::int64_t t_ns, double busTime_s);
  void onEmergency(const protocol::Emergency& e, std::int64_t t_ns, double busTime_s);
  void onNmt(const protocol::NmtCommand& c, std::int64_t t_ns, double busTime_s);
  std::vector<NodeRow> rows(std::int64_t now_ns, double busNow_s) const;
  const std::deque<EmcyRecord>& emcyHistory() const { return emcy_; }
  const std::deque<NmtRecord>& nmtHistory() const { return nmt_; }
  std::uint64_t emcyTotal() const { return emcyTotal_; }

 private:
  struct State {
    std::optional<protocol::NmtState> nmt;
    std::uint64_t heartbeats = 0;
    std::int64_t lastHeartbeat_ns = 0;
    double lastHeartbeatBus_s = 0.0;
    std::uint64_t emcys = 0;
    std::optional<EmcyRecord> lastEmcy;
  };
  static std::size_t slot(protocol::NodeId n);
  double timeout_s_;
  State nodes_[std::size(protocol::kAllNodes)]{};
  std::deque<EmcyRecord> emcy_;
  std::deque<NmtRecord> nmt_;
  std::uint64_t emcyTotal_ = 0;
};

}  // namespace adcs::bench::watch
