#include "adcs/daemon/obc_script.hpp"

#include <fmt/format.h>
#include <optional>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/object_dictionary.hpp"

namespace adcs::daemon {
namespace p = adcs::protocol;

namespace {
p::AdcsMode modeFromName(const std::string& s) {
  if (s == "detumbling") return p::AdcsMode::Detumbling;
  if (s == "nominal") return p::AdcsMode::Nominal;
  if (s == "safe") return p::AdcsMode::Safe;
  return p::AdcsMode::Standby;
}

p::NmtCommandSpecifier nmtFromName(const std::string& s) {
  if (s == "stop") return p::NmtCommandSpecifier::Stop;
  if (s == "preop") return p::NmtCommandSpecifier::EnterPreOperational;
  if (s == "reset") return p::NmtCommandSpecifier::ResetNode;
  if (s == "reset-comm") return p::NmtCommandSpecifier::ResetCommunication;
  return p::NmtCommandSpecifier::Start;
}

const p::OdEntry* findByName(const std::string& name) {
  for (const auto& e : p::adcsObjectDictionary()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}
}  // namespace

std::string sdoAbortText(std::uint32_t code) {
  return fmt::format("SDO abort 0x{:08X} ({})", code, p::describe(static_cast<p::SdoAbortCode>(code)));
}

ObcScript::ObcScript(std::vector<ObcCommand> commands, std::string tleLine1, std::string tleLine2)
    : commands_(std::move(commands)), tle1_(std::move(tleLine1)), tle2_(std::move(tleLine2)), client_(p::NodeId::Adcs) {}

ObcScript::Job ObcScript::build(const ObcCommand& c) const {
  Job j;
  j.t_s = c.t_s;
  switch (c.action) {
    case ObcAction::Mode: {
      j.what = "mode " + c.value;
      j.address = p::od::kModeRequest;
      const p::OdEntry* e = p::findOdEntry(p::adcsObjectDictionary(), j.address);
      if (e == nullptr) {
        j.buildError = "the ICD has no mode-request entry";
        break;
      }
      j.bytes.resize(p::odTypeSize(e->type));
      if (auto n = p::odBytesFromRaw(*e, static_cast<std::int64_t>(modeFromName(c.value)), j.bytes); !n) {
        j.buildError = sdoAbortText(p::toRaw(n.error()));
      }
      break;
    }
    case ObcAction::UploadTle: {
      j.what = "upload-tle";
      j.address = p::od::kTleUpload;
      const std::string& l1 = c.tleLine1.empty() ? tle1_ : c.tleLine1;
      const std::string& l2 = c.tleLine2.empty() ? tle2_ : c.tleLine2;
      if (l1.empty() || l2.empty()) {
        j.buildError = "no TLE to upload (the scenario orbit is not a TLE and the command gives none)";
        break;
      }
      const std::string text = l1 + "\n" + l2 + "\n";
      j.bytes.assign(text.begin(), text.end());
      break;
    }
    case ObcAction::Set: {
      j.what = fmt::format("set {} = {}", c.value, c.number);
      const p::OdEntry* e = findByName(c.value);
      if (e == nullptr) {
        j.buildError = fmt::format("no object-dictionary entry named '{}' (docs/icd.md)", c.value);
        break;
      }
      j.address = {e->index, e->subindex};
      auto raw = p::odRawFromPhysical(*e, c.number);
      if (!raw) {
        j.buildError = sdoAbortText(p::toRaw(raw.error()));
        break;
      }
      j.bytes.resize(p::odTypeSize(e->type));
      if (auto n = p::odBytesFromRaw(*e, *raw, j.bytes); !n) j.buildError = sdoAbortText(p::toRaw(n.error()));
      break;
    }
    case ObcAction::Nmt: {
      j.what = "nmt " + c.value;
      j.nmt = true;
      j.nmtFrame = p::encode(p::NmtCommand{nmtFromName(c.value), p::toRaw(p::NodeId::Adcs)});
      break;
    }
  }
  return j;
}

void ObcScript::finish(bool ok, const std::string& error) {
  outcomes_.push_back({current_.t_s, current_.what, ok, error});
  if (!ok) ++failures_;
  running_ = false;
}

void ObcScript::start(std::int64_t now_ns, std::vector<p::CanFrame>& out) {
  while (!running_ && !queue_.empty()) {
    current_ = std::move(queue_.front());
    queue_.pop_front();
    running_ = true;
    if (!current_.buildError.empty()) {
      finish(false, current_.buildError);
      continue;
    }
    if (current_.nmt) {
      out.push_back(current_.nmtFrame);
      finish(true, "");
      continue;
    }
    auto f = client_.startDownload(current_.address, current_.bytes, now_ns);
    if (!f) {
      finish(false, "SDO client refused the transfer");
      continue;
    }
    out.push_back(*f);
  }
}

void ObcScript::poll(std::int64_t now_ns, std::vector<p::CanFrame>& out) {
  while (next_ < commands_.size() && static_cast<std::int64_t>(commands_[next_].t_s * 1e9) <= now_ns) {
    queue_.push_back(build(commands_[next_]));
    ++next_;
  }
  if (running_ && !current_.nmt) {
    const p::SdoClientStep step = client_.poll(now_ns);
    if (step.toSend) out.push_back(*step.toSend);
    if (step.state == p::SdoTransferState::Aborted) {
      finish(false, fmt::format("no answer: {}", sdoAbortText(step.abortCode.value_or(0))));
    }
  }
  start(now_ns, out);
}

void ObcScript::onAdcsRestart(std::int64_t now_ns, std::vector<p::CanFrame>& out) {
  const double now_s = static_cast<double>(now_ns) * 1e-9;
  std::optional<std::size_t> lastMode;
  for (std::size_t i = 0; i < next_; ++i) {
    const ObcCommand& c = commands_[i];
    if (c.action == ObcAction::Mode) lastMode = i;
    if (c.action != ObcAction::UploadTle && c.action != ObcAction::Set) continue;
    Job j = build(c);
    j.t_s = now_s;
    j.what += " (after ADCS restart)";
    queue_.push_back(std::move(j));
  }
  if (lastMode) {
    Job j = build(commands_[*lastMode]);
    j.t_s = now_s;
    j.what += " (after ADCS restart)";
    queue_.push_back(std::move(j));
  }
  start(now_ns, out);
}

void ObcScript::onSdoResponse(const p::CanFrame& frame, std::int64_t now_ns, std::vector<p::CanFrame>& out) {
  if (!running_) return;
  const p::SdoClientStep step = client_.onFrame(frame, now_ns);
  if (step.toSend) out.push_back(*step.toSend);
  if (step.state == p::SdoTransferState::Completed) {
    finish(true, "");
  } else if (step.state == p::SdoTransferState::Aborted) {
    finish(false, sdoAbortText(step.abortCode.value_or(0)));
  }
  start(now_ns, out);
}

}  // namespace adcs::daemon
