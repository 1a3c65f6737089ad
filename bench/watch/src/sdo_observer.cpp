#include "adcs/bench/watch/sdo_observer.hpp"

#include <fmt/format.h>

#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/bench/watch/telemetry.hpp"

namespace adcs::bench::watch {
namespace p = adcs::protocol;

namespace {
const p::OdEntry* entryOf(p::SdoAddress a) { return p::findOdEntry(p::adcsObjectDictionary(), a); }

std::string entryName(p::SdoAddress a) {
  if (const auto* e = entryOf(a)) return std::string(e->name);
  return fmt::format("0x{:04X}:{}", a.index, a.subindex);
}

std::optional<double> physical(p::SdoAddress a, std::span<const std::uint8_t> bytes) {
  const auto* e = entryOf(a);
  if (e == nullptr || e->type == p::OdType::VisibleString) return std::nullopt;
  const std::size_t n = p::odTypeSize(e->type);
  if (bytes.size() < n) return std::nullopt;
  auto raw = p::odRawFromBytes(*e, bytes.first(n));
  if (!raw) return std::nullopt;
  return p::odPhysicalFromRaw(*e, *raw);
}

std::string profileText(int id) {
  switch (id) {
    case 0: return "S-01 stand-by";
    case 1: return "D-01 detumbling";
    case 2: return "N-01 nadir";
    default: return "?";
  }
}
}  // namespace

void SdoObserver::onRequest(const p::SdoRequest& r, std::int64_t t_ns, double busTime_s) {
  if (r.server != p::NodeId::Adcs) return;
  auto pdu = p::decodeSdoClientPdu(r.payload);
  if (!pdu) {
    ++malformed_;
    return;
  }
  SdoRecord rec;
  rec.t_ns = t_ns;
  rec.busTime_s = busTime_s;
  if (const auto* d = std::get_if<p::SdoInitiateDownload>(&*pdu)) {
    rec.kind = d->expedited ? "write" : "segmented write";
    rec.address = d->address;
    if (d->expedited) rec.value = physical(d->address, d->data);
  } else if (const auto* u = std::get_if<p::SdoInitiateUpload>(&*pdu)) {
    rec.kind = "read";
    rec.address = u->address;
  } else if (const auto* a = std::get_if<p::SdoAbortTransfer>(&*pdu)) {
    rec.kind = "abort";
    rec.address = a->address;
    rec.result = fmt::format("client abort 0x{:08X}: {}", a->code, p::describe(static_cast<p::SdoAbortCode>(a->code)));
    open_.reset();
  } else {
    return;  // segments of a transfer already recorded
  }
  ++requests_;
  rec.entry = entryName(rec.address);
  if (const auto* e = entryOf(rec.address)) rec.unit = std::string(e->unit);
  history_.push_back(std::move(rec));
  if (history_.size() > kHistory) {
    history_.pop_front();
    if (open_) open_ = *open_ == 0 ? std::optional<std::size_t>{} : std::optional<std::size_t>{*open_ - 1};
  }
  if (history_.back().kind != "abort") open_ = history_.size() - 1;
}

void SdoObserver::onResponse(const p::SdoResponse& r, std::int64_t, double) {
  if (r.server != p::NodeId::Adcs) return;
  auto pdu = p::decodeSdoServerPdu(r.payload);
  if (!pdu) {
    ++malformed_;
    return;
  }
  if (!open_ || *open_ >= history_.size()) return;
  SdoRecord& rec = history_[*open_];
  if (const auto* a = std::get_if<p::SdoAbortTransfer>(&*pdu)) {
    rec.result = fmt::format("aborted 0x{:08X}: {}", a->code, p::describe(static_cast<p::SdoAbortCode>(a->code)));
    open_.reset();
  } else if (std::holds_alternative<p::SdoInitiateDownloadResponse>(*pdu)) {
    if (rec.kind == "write") {
      rec.result = "accepted";
      accepted(rec);
      open_.reset();
    }
  } else if (const auto* u = std::get_if<p::SdoInitiateUploadResponse>(&*pdu)) {
    rec.result = "answered";
    if (u->expedited) rec.value = physical(rec.address, u->data);
    open_.reset();
  } else if (const auto* seg = std::get_if<p::SdoDownloadSegmentResponse>(&*pdu)) {
    (void)seg;  // the last segment's confirmation cannot be told from the others without the request
    rec.result = "in progress";
  }
}

void SdoObserver::accepted(const SdoRecord& r) {
  std::string what;
  if (r.address == p::od::kModeRequest && r.value) {
    what = fmt::format("mode request: {}", adcsModeName(static_cast<p::AdcsMode>(static_cast<int>(*r.value))));
  } else if (r.address.index == p::od::kAttitudeProfile && r.address.subindex == 1 && r.value) {
    what = fmt::format("profile {} ({})", static_cast<int>(*r.value), profileText(static_cast<int>(*r.value)));
  } else if (r.address.index == p::od::kAttitudeProfile && r.address.subindex == 6) {
    what = "profile applied";
  } else {
    return;
  }
  timeline_.push_back(ProfileChange{r.busTime_s, std::move(what)});
  if (timeline_.size() > kHistory) timeline_.pop_front();
}

}  // namespace adcs::bench::watch
