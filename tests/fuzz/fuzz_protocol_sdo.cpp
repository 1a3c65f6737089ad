// libFuzzer target over the SDO server state machine (with the ADCS object dictionary) and the SDO
// client state machine. Each 13-byte record is one event: a request to the server, a poll after a
// time step, or a response fed to a client transfer. Invariants: every server reply is an 8-byte
// frame on 0x590 that decodes; after an abort the server is idle; the handler only ever sees values
// that passed odCheckWrite (so e.g. no unvalidated TLE ever reaches the application).
#include <array>
#include <cstddef>
#include <cstdint>

#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo_client.hpp"
#include "adcs/protocol/sdo_server.hpp"
#include "fuzz_common.hpp"

using namespace adcs::protocol;

namespace {

class CheckingStore : public OdHandler {
 public:
  tl::expected<std::size_t, SdoAbortCode> read(const OdEntry& e, std::span<std::uint8_t> out) override {
    const std::size_t n = odTypeSize(e.type) != 0 ? odTypeSize(e.type) : (last_ % (e.maxSize + 1));
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>('A' + (i % 26));
    return n;
  }
  tl::expected<void, SdoAbortCode> write(const OdEntry& e, std::span<const std::uint8_t> v) override {
    ADCS_FUZZ_CHECK(odCheckWrite(e, v).has_value());
    last_ = v.size();
    if (v.size() == 3) return tl::unexpected(SdoAbortCode::CannotStore);  // application refusals happen too
    return {};
  }

 private:
  std::size_t last_ = 20;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckingStore store;
  SdoServer server(NodeId::Adcs, adcsObjectDictionary(), store);
  SdoClient client(NodeId::Adcs);
  std::int64_t now = 0;
  std::array<std::uint8_t, 160> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i);

  for (std::size_t off = 0; off + 1 < size; off += fuzz::kRecord + 1) {
    const std::uint8_t ctl = data[off];
    CanFrame f = fuzz::frameFrom(data + off + 1, size - off - 1);
    now += static_cast<std::int64_t>(ctl >> 3) * 100'000'000;  // 0..3.1 s steps reach the timeout
    switch (ctl & 0x07) {
      case 0:  // well-formed SDO request to our server
      case 1:
        f.id = 0x610;
        f.extended = f.rtr = f.error = false;
        f.dlc = 8;
        [[fallthrough]];
      case 2: {  // arbitrary frame (any id/dlc/flags)
        if (auto r = server.onFrame(f, now)) {
          ADCS_FUZZ_CHECK(r->id == 0x590 && r->dlc == 8 && !r->extended && !r->rtr);
          auto pdu = decodeSdoServerPdu(r->data);
          ADCS_FUZZ_CHECK(pdu.has_value());
          if (std::holds_alternative<SdoAbortTransfer>(*pdu)) ADCS_FUZZ_CHECK(!server.busy());
        }
        break;
      }
      case 3:
        if (auto r = server.poll(now)) ADCS_FUZZ_CHECK(r->id == 0x590 && !server.busy());
        break;
      case 4:  // start a client transfer of fuzz-chosen size / address
        if (!client.busy()) {
          const SdoAddress a{static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8)), f.data[2]};
          if ((f.data[3] & 1) != 0) {
            (void)client.startUpload(a, now);
          } else {
            (void)client.startDownload(a, std::span(payload.data(), 1 + f.data[4] % payload.size()), now);
          }
        }
        break;
      default: {  // response to the client
        f.id = 0x590;
        f.extended = f.rtr = f.error = false;
        const auto step = (ctl & 0x07) == 7 ? client.poll(now) : client.onFrame(f, now);
        if (step.toSend) ADCS_FUZZ_CHECK(step.toSend->id == 0x610 && step.toSend->dlc == 8);
        if (step.abortCode) ADCS_FUZZ_CHECK(step.state == SdoTransferState::Aborted && !client.busy());
        ADCS_FUZZ_CHECK(client.uploadedData().size() <= kSdoMaxObjectSize);
        break;
      }
    }
  }
  return 0;
}
