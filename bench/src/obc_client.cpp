#include "adcs/bench/obc_client.hpp"

#include <chrono>
#include <fmt/format.h>

namespace adcs::bench {
namespace p = adcs::protocol;
namespace t = adcs::protocol::transport;

namespace {
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ObcClient::ObcClient(std::unique_ptr<t::Bus> bus, double timeout_s)
    : bus_(std::move(bus)), timeout_ns_(static_cast<std::int64_t>(timeout_s * 1e9)), client_(p::NodeId::Adcs, timeout_ns_) {}

tl::expected<std::vector<std::uint8_t>, ObcFailure> ObcClient::transfer(p::SdoAddress a, const std::vector<std::uint8_t>* download) {
  const std::int64_t t0 = nowNs();
  auto first = download ? client_.startDownload(a, *download, t0) : client_.startUpload(a, t0);
  if (!first) return tl::make_unexpected(ObcFailure{2, "the SDO client refused the request (empty or too large)"});
  if (auto r = bus_->send(*first); !r) return tl::make_unexpected(ObcFailure{3, r.error().message});
  while (true) {
    auto rx = bus_->receive(std::chrono::milliseconds(20));
    if (!rx) return tl::make_unexpected(ObcFailure{3, rx.error().message});
    const std::int64_t now = nowNs();
    p::SdoClientStep step = *rx ? client_.onFrame((*rx)->frame, now) : client_.poll(now);
    if (step.toSend) (void)bus_->send(*step.toSend);
    if (step.state == p::SdoTransferState::Completed) {
      const auto d = client_.uploadedData();
      return std::vector<std::uint8_t>(d.begin(), d.end());
    }
    if (step.state == p::SdoTransferState::Aborted) {
      const std::uint32_t code = step.abortCode.value_or(0);
      if (!step.abortedByServer && code == p::toRaw(p::SdoAbortCode::Timeout)) {
        return tl::make_unexpected(ObcFailure{1, fmt::format("no answer from the ADCS (node 0x10) within {:.1f} s on {} "
                                                             "(is adcs-fsw running on this bus?)",
                                                             static_cast<double>(timeout_ns_) * 1e-9, bus_->uri())});
      }
      return tl::make_unexpected(ObcFailure{1, fmt::format("SDO abort 0x{:08X} from the {}: {}", code,
                                                           step.abortedByServer ? "ADCS" : "client",
                                                           p::describe(static_cast<p::SdoAbortCode>(code)))});
    }
  }
}

tl::expected<void, ObcFailure> ObcClient::sendFrame(const p::CanFrame& f) {
  if (auto r = bus_->send(f); !r) return tl::make_unexpected(ObcFailure{3, r.error().message});
  return {};
}

void ObcClient::listen(double wait_s, std::optional<p::Heartbeat>& hb, std::optional<p::AdcsRateEstimate>& rate,
                       std::optional<p::AdcsResidualDipole>* residual) {
  const std::int64_t end = nowNs() + static_cast<std::int64_t>(wait_s * 1e9);
  while (nowNs() < end) {
    auto rx = bus_->receive(std::chrono::nanoseconds(end - nowNs()));
    if (!rx || !*rx) continue;
    auto m = p::decode((*rx)->frame);
    if (!m) continue;
    if (auto* h = std::get_if<p::Heartbeat>(&*m); h && h->node == p::NodeId::Adcs) hb = *h;
    if (auto* r = std::get_if<p::AdcsRateEstimate>(&*m)) rate = *r;
    if (auto* d = std::get_if<p::AdcsResidualDipole>(&*m); d && residual != nullptr) *residual = *d;
  }
}

tl::expected<std::vector<std::uint8_t>, ObcFailure> numericBytes(const p::OdEntry& e, double value) {
  auto raw = p::odRawFromPhysical(e, value);
  if (!raw) return tl::make_unexpected(ObcFailure{2, fmt::format("{} = {}: {}", e.name, value, p::describe(raw.error()))});
  std::vector<std::uint8_t> b(p::odTypeSize(e.type));
  if (auto n = p::odBytesFromRaw(e, *raw, b); !n) return tl::make_unexpected(ObcFailure{2, std::string(p::describe(n.error()))});
  return b;
}

tl::expected<void, ObcFailure> ObcClient::requestMode(const std::string& mode) {
  const int code = mode == "standby" ? 0 : mode == "detumbling" ? 1 : mode == "nominal" ? 2 : mode == "safe" ? 3 : -1;
  if (code < 0) return tl::make_unexpected(ObcFailure{2, fmt::format("unknown mode '{}': standby, detumbling, nominal or safe", mode)});
  const p::OdEntry* e = p::findOdEntry(p::adcsObjectDictionary(), p::od::kModeRequest);
  auto b = numericBytes(*e, code);
  if (!b) return tl::make_unexpected(b.error());
  auto r = transfer({e->index, e->subindex}, &*b);
  if (!r) return tl::make_unexpected(r.error());
  return {};
}

tl::expected<void, ObcFailure> ObcClient::nmt(const std::string& command) {
  std::optional<p::NmtCommandSpecifier> cs;
  if (command == "start") cs = p::NmtCommandSpecifier::Start;
  if (command == "stop") cs = p::NmtCommandSpecifier::Stop;
  if (command == "preop") cs = p::NmtCommandSpecifier::EnterPreOperational;
  if (command == "reset") cs = p::NmtCommandSpecifier::ResetNode;
  if (command == "reset-comm") cs = p::NmtCommandSpecifier::ResetCommunication;
  if (!cs) return tl::make_unexpected(ObcFailure{2, fmt::format("unknown NMT command '{}': start, stop, preop, reset or reset-comm", command)});
  return sendFrame(p::encode(p::NmtCommand{*cs, p::toRaw(p::NodeId::Adcs)}));
}

}  // namespace adcs::bench
