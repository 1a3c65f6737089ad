#pragma once
// The OBC's scripted commands of a scenario ([[obc.command]]), played by adcs-plantd as the OBC node:
// mode requests, TLE upload, parameter writes through the ADCS SDO server, and NMT commands. One SDO
// transfer at a time (CiA 301 SDO is one transfer per client/server pair); later commands queue.
// Time is sim time (ns), so a lock-step run is deterministic. Outcomes are recorded, never dropped.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "adcs/daemon/run_config.hpp"
#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/sdo_client.hpp"

namespace adcs::daemon {

struct ObcOutcome {
  double t_s = 0.0;          // when the command was issued
  std::string what;          // "mode detumbling", "upload-tle", ...
  bool ok = false;
  std::string error;         // abort text when !ok
};

class ObcScript {
 public:
  // tleLine1/2: the scenario's orbit TLE for upload-tle commands without their own lines.
  ObcScript(std::vector<ObcCommand> commands, std::string tleLine1, std::string tleLine2);

  // Issues the commands due at sim time now_ns (and continues the running transfer). Appends frames.
  void poll(std::int64_t now_ns, std::vector<protocol::CanFrame>& out);
  // The ADCS restarted (a boot-up heartbeat after it had been heard; the session has sent NMT start): as
  // a CiA 302 configuration manager re-configures a booted node, the configuration the script gave it
  // so far is sent again, in order, from now: every TLE upload and parameter write issued, then the last
  // mode request (NMT commands are not repeated). Recorded as "... (after ADCS restart)".
  void onAdcsRestart(std::int64_t now_ns, std::vector<protocol::CanFrame>& out);
  // An SDO response of the ADCS (0x590).
  void onSdoResponse(const protocol::CanFrame& frame, std::int64_t now_ns, std::vector<protocol::CanFrame>& out);

  const std::vector<ObcOutcome>& outcomes() const { return outcomes_; }
  std::size_t pending() const { return queue_.size() + (running_ ? 1u : 0u); }
  std::uint64_t failures() const { return failures_; }

 private:
  struct Job {
    double t_s;
    std::string what;
    bool nmt = false;
    protocol::CanFrame nmtFrame{};
    protocol::SdoAddress address{};
    std::vector<std::uint8_t> bytes;
    std::string buildError;  // a command that could not be encoded (unknown parameter name, bad value)
  };
  Job build(const ObcCommand& c) const;
  void start(std::int64_t now_ns, std::vector<protocol::CanFrame>& out);
  void finish(bool ok, const std::string& error);

  std::vector<ObcCommand> commands_;
  std::size_t next_ = 0;
  std::string tle1_, tle2_;
  std::deque<Job> queue_;
  bool running_ = false;
  Job current_{};
  protocol::SdoClient client_;
  std::vector<ObcOutcome> outcomes_;
  std::uint64_t failures_ = 0;
};

// Bytes of a numeric OD entry for a physical value; error text when the entry is unknown or the value
// out of range. Shared with adcs-obc.
std::string sdoAbortText(std::uint32_t code);

}  // namespace adcs::daemon
