#pragma once
// The OBC side of the ADCS's SDO and NMT (issue 6), shared by adcs-obc and `adcs-bench watch
// --allow-commands`, so a command from the watch page goes through exactly the code of the command tool:
// protocol::SdoClient over one bus, answer timeout, abort codes in words.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo_client.hpp"
#include "adcs/protocol/transport/bus.hpp"

namespace adcs::bench {

struct ObcFailure {
  int code;  // adcs-obc's exit status: 1 SDO abort / no answer, 2 bad request, 3 bus error
  std::string text;
};

class ObcClient {
 public:
  ObcClient(std::unique_ptr<protocol::transport::Bus> bus, double timeout_s);

  // One SDO transfer to the ADCS (node 0x10); returns the uploaded bytes for an upload.
  tl::expected<std::vector<std::uint8_t>, ObcFailure> transfer(protocol::SdoAddress a, const std::vector<std::uint8_t>* download);
  tl::expected<void, ObcFailure> sendFrame(const protocol::CanFrame& f);
  // Listen for up to `wait_s`; the latest ADCS heartbeat and rate/mode frames.
  void listen(double wait_s, std::optional<protocol::Heartbeat>& hb, std::optional<protocol::AdcsRateEstimate>& rate,
              std::optional<protocol::AdcsResidualDipole>* residual = nullptr);

  // Requests an ADCS mode (OD 0x2000): standby, detumbling, nominal, safe.
  tl::expected<void, ObcFailure> requestMode(const std::string& mode);
  // NMT to the ADCS: start, stop, preop, reset, reset-comm.
  tl::expected<void, ObcFailure> nmt(const std::string& command);
  const protocol::transport::Bus& bus() const { return *bus_; }

 private:
  std::unique_ptr<protocol::transport::Bus> bus_;
  std::int64_t timeout_ns_;
  protocol::SdoClient client_;
};

// The raw bytes of a numeric entry's physical value (scaled, range-checked).
tl::expected<std::vector<std::uint8_t>, ObcFailure> numericBytes(const protocol::OdEntry& e, double value);

}  // namespace adcs::bench
