#include "adcs/bench/watch/node_table.hpp"

#include "adcs/bench/watch/emcy_text.hpp"

namespace adcs::bench::watch {
namespace p = adcs::protocol;

std::string_view nmtStateName(p::NmtState s) {
  switch (s) {
    case p::NmtState::BootUp: return "boot-up";
    case p::NmtState::Stopped: return "stopped";
    case p::NmtState::Operational: return "operational";
    case p::NmtState::PreOperational: return "pre-operational";
  }
  return "?";
}

std::string_view nmtCommandName(p::NmtCommandSpecifier c) {
  switch (c) {
    case p::NmtCommandSpecifier::Start: return "start";
    case p::NmtCommandSpecifier::Stop: return "stop";
    case p::NmtCommandSpecifier::EnterPreOperational: return "enter pre-operational";
    case p::NmtCommandSpecifier::ResetNode: return "reset node";
    case p::NmtCommandSpecifier::ResetCommunication: return "reset communication";
  }
  return "?";
}

std::size_t NodeTable::slot(p::NodeId n) {
  for (std::size_t i = 0; i < std::size(p::kAllNodes); ++i) {
    if (p::kAllNodes[i] == n) return i;
  }
  return 0;  // the codec only yields ICD nodes
}

void NodeTable::onHeartbeat(const p::Heartbeat& h, std::int64_t t_ns, double busTime_s) {
  State& s = nodes_[slot(h.node)];
  s.nmt = h.state;
  ++s.heartbeats;
  s.lastHeartbeat_ns = t_ns;
  s.lastHeartbeatBus_s = busTime_s;
}

void NodeTable::onEmergency(const p::Emergency& e, std::int64_t t_ns, double busTime_s) {
  EmcyRecord r;
  r.t_ns = t_ns;
  r.busTime_s = busTime_s;
  r.node = e.node;
  r.code = e.errorCode;
  r.errorRegister = e.errorRegister;
  r.faultCode = e.manufacturer[0];
  r.codeText = emcyCodeText(e.errorCode);
  r.registerText = errorRegisterText(e.errorRegister);
  if (e.node == p::NodeId::Adcs) r.faultText = adcsFaultText(r.faultCode);
  State& s = nodes_[slot(e.node)];
  ++s.emcys;
  ++emcyTotal_;
  s.lastEmcy = r;
  emcy_.push_back(std::move(r));
  if (emcy_.size() > kHistory) emcy_.pop_front();
}

void NodeTable::onNmt(const p::NmtCommand& c, std::int64_t t_ns, double busTime_s) {
  nmt_.push_back(NmtRecord{t_ns, busTime_s, c});
  if (nmt_.size() > kHistory) nmt_.pop_front();
}

std::vector<NodeRow> NodeTable::rows(std::int64_t now_ns, double busNow_s) const {
  std::vector<NodeRow> out;
  for (std::size_t i = 0; i < std::size(p::kAllNodes); ++i) {
    const State& s = nodes_[i];
    NodeRow r;
    r.node = p::kAllNodes[i];
    r.name = std::string(p::nodeName(r.node));
    r.nmtState = s.nmt;
    r.heartbeats = s.heartbeats;
    if (s.heartbeats > 0) {
      r.heartbeatAge_s = static_cast<double>(now_ns - s.lastHeartbeat_ns) * 1e-9;
      r.heartbeatBusAge_s = busNow_s - s.lastHeartbeatBus_s;
      // Both clocks: bus time is what the ICD's consumers use (lock-step runs far faster than real
      // time), wall time catches a bus that went quiet (no SYNC, so bus time stands still).
      r.alive = *r.heartbeatAge_s <= timeout_s_ && *r.heartbeatBusAge_s <= timeout_s_;
    }
    r.emcys = s.emcys;
    r.lastEmcy = s.lastEmcy;
    r.errorRegister = s.lastEmcy ? s.lastEmcy->errorRegister : 0;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace adcs::bench::watch
