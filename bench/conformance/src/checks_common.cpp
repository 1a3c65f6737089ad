// Rules for both targets: identifiers and DLCs, value ranges, heartbeat period, boot-up, NMT states,
// malformed and unknown frames, NMT addressing (docs/icd.md "Conformance rules").
#include <algorithm>
#include <array>
#include <cstdlib>

#include <fmt/format.h>

#include "adcs/protocol/frame_text.hpp"
#include "check_helpers.hpp"
#include "checks.hpp"

namespace adcs::bench::conformance::checks {
namespace p = adcs::protocol;
using namespace detail;

namespace {
constexpr std::array<std::uint32_t, 7> kFswPdos{0x190, 0x290, 0x390, 0x490, 0x1D0, 0x3D0, 0x213};
constexpr std::array<std::uint32_t, 3> kBmxPdos{0x191, 0x291, 0x391};

template <std::size_t N>
bool in(const std::array<std::uint32_t, N>& a, std::uint32_t id) {
  return std::find(a.begin(), a.end(), id) != a.end();
}

// Time of the n-th (1-based) SYNC of the SYNC producer after t (the first cycle after a command may be
// one already in flight); nullopt when there is none.
std::optional<std::int64_t> nthSyncAfter(const std::vector<Cycle>& cs, std::int64_t t, int n) {
  for (const auto& c : cs) {
    if (c.t_ns > t && --n == 0) return c.t_ns;
  }
  return std::nullopt;
}

bool syncFromTool(const Trace& tr) { return tr.target == Target::Fsw; }
}  // namespace

CheckResult idsAndDlc(const Trace& tr, const Rule&) {
  std::size_t n = 0;
  for (const auto& f : tr.frames) {
    if (!isTarget(f)) continue;
    ++n;
    const auto& fr = f.frame;
    if (fr.extended || fr.rtr || fr.error) {
      return fail(fmt::format("{} frame id 0x{:X} (only standard data frames are valid)",
                              fr.extended ? "29-bit" : (fr.rtr ? "RTR" : "error"), fr.id));
    }
    if (!producedBy(tr.target, fr.id)) return fail(fmt::format("{} is not a COB-ID of the {} (COB-ID map)", hex3(fr.id), toString(tr.target)));
    const auto dlc = p::expectedDlc(fr.id);
    if (!dlc || *dlc != fr.dlc) return fail(fmt::format("{} ({}) with DLC {}, expected {}", hex3(fr.id), p::messageName(fr.id), fr.dlc, dlc ? *dlc : 0));
  }
  if (n == 0) return fail("no frame from the target");
  return pass(fmt::format("{} frames, all standard data frames with the ICD's COB-ID and DLC", n));
}

CheckResult valueRanges(const Trace& tr, const Rule&) {
  std::size_t n = 0;
  for (const auto& f : tr.frames) {
    if (!isTarget(f) || !isStandardData(f.frame)) continue;
    const auto dlc = p::expectedDlc(f.frame.id);
    if (!dlc || *dlc != f.frame.dlc) continue;  // ICD-001's concern
    ++n;
    if (auto m = p::decode(f.frame); !m) {
      return fail(fmt::format("{} ({}) rejected by the codec: {} {}", hex3(f.frame.id), p::messageName(f.frame.id),
                              p::toString(m.error().code), m.error().field));
    }
  }
  if (n == 0) return fail("no well-formed frame from the target");
  return pass(fmt::format("{} frames decode (no reserved code, value in range, valid enum)", n));
}

CheckResult heartbeatPeriod(const Trace& tr, const Rule&) {
  const auto w = window(tr, "op.begin", "op.end");
  if (!w) return fail("the operational phase was not reached");
  const auto& o = tr.options;
  std::string summary;
  for (std::uint32_t id : heartbeatIds(tr.target)) {
    std::vector<std::int64_t> ts;
    for (const auto* f : targetFrames(tr, id)) {
      if (w->contains(f->t_ns) && f->frame.dlc == 1 && f->frame.data[0] == 0x05) ts.push_back(f->t_ns);
    }
    if (ts.size() < 2) return fail(fmt::format("{}: {} operational heartbeat(s) in {} (need 2)", hex3(id), ts.size(), ms(w->end - w->begin)));
    std::int64_t worst = 0;
    for (std::size_t i = 1; i < ts.size(); ++i) {
      const std::int64_t d = ts[i] - ts[i - 1];
      if (absNs(d - o.heartbeatPeriod_ns) > o.heartbeatTolerance_ns) {
        return fail(fmt::format("{}: heartbeat interval {} (expected {} +- {})", hex3(id), ms(d), ms(o.heartbeatPeriod_ns), ms(o.heartbeatTolerance_ns)));
      }
      worst = std::max(worst, absNs(d - o.heartbeatPeriod_ns));
    }
    summary += fmt::format("{}{}: {} intervals, worst error {}", summary.empty() ? "" : "; ", hex3(id), ts.size() - 1, ms(worst));
  }
  return pass(summary);
}

CheckResult bootUp(const Trace& tr, const Rule&) {
  if (tr.recorded) {
    // A recording shows the boot-up only when it starts at the target's boot: CiA 301 makes the boot-up
    // a node's first frame after reset, so a log whose first frame of the target is something else
    // started later (or the target never booted on it), and the rule cannot be judged.
    const auto first = std::find_if(tr.frames.begin(), tr.frames.end(), [](const TraceFrame& f) { return isTarget(f); });
    if (first == tr.frames.end()) return fail("no frame from the target");
    const auto ids = heartbeatIds(tr.target);
    const bool hb = isStandardData(first->frame) && std::find(ids.begin(), ids.end(), first->frame.id) != ids.end() && first->frame.dlc == 1;
    if (!hb || first->frame.data[0] != 0x00) {
      return skip(fmt::format("the log does not start at the {}'s boot (its first frame is {}): boot-up not judged",
                              toString(tr.target), p::formatFrameText(first->frame)));
    }
  } else if (tr.target == Target::Fsw) {
    const auto reset = tr.mark("nmt.reset");
    if (!reset) return fail("no NMT reset node was sent");
    for (const auto* f : targetFrames(tr, 0x710)) {
      if (f->t_ns <= *reset || f->t_ns - *reset > 1'000'000'000) continue;
      if (f->frame.data[0] == 0x00) return pass(fmt::format("boot-up {} after NMT reset node", ms(f->t_ns - *reset)));
    }
    return fail("no boot-up heartbeat (0x710, state 0x00) within 1 s of NMT reset node");
  }
  // The plant (and a recording of either): each node's first heartbeat is its boot-up, sent once.
  std::string summary;
  for (std::uint32_t id : heartbeatIds(tr.target)) {
    const auto hb = targetFrames(tr, id);
    if (hb.empty()) return fail(fmt::format("{}: no heartbeat", hex3(id)));
    if (hb.front()->frame.data[0] != 0x00) {
      return fail(fmt::format("{}: first heartbeat has state 0x{:02X}, not boot-up (was the tool started before the target?)", hex3(id), hb.front()->frame.data[0]));
    }
    // A further boot-up needs a reset in between. A live run resets no plant node; a recording may show
    // the OBC's NMT reset node / reset communication (0x81 / 0x82) to the node or to all.
    const auto node = static_cast<std::uint8_t>(id & 0x7Fu);
    const auto resetBetween = [&](std::int64_t a, std::int64_t b) {
      return tr.recorded && std::any_of(tr.frames.begin(), tr.frames.end(), [&](const TraceFrame& f) {
               const auto& fr = f.frame;
               return f.t_ns > a && f.t_ns <= b && isStandardData(fr) && fr.id == p::cob::kNmt && fr.dlc == 2 &&
                      (fr.data[0] == 0x81 || fr.data[0] == 0x82) && (fr.data[1] == 0 || fr.data[1] == node);
             });
    };
    std::int64_t lastBoot = hb.front()->t_ns;
    int unexplained = 0, resets = 0;
    for (const auto* f : hb) {
      if (f == hb.front() || f->frame.data[0] != 0x00) continue;
      if (resetBetween(lastBoot, f->t_ns)) {
        ++resets;
      } else {
        ++unexplained;
      }
      lastBoot = f->t_ns;
    }
    if (unexplained != 0) return fail(fmt::format("{}: {} boot-up messages without a reset", hex3(id), 1 + unexplained + resets));
    summary += fmt::format("{}{}{}", summary.empty() ? "boot-up first from " : ", ", hex3(id),
                           resets != 0 ? fmt::format(" (again after {} NMT reset(s))", resets) : std::string());
  }
  return pass(summary);
}

CheckResult pdosOnlyOperational(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, syncFromTool(tr));
  const bool fsw = tr.target == Target::Fsw;
  const auto isPdo = [&](std::uint32_t id) { return fsw ? in(kFswPdos, id) : in(kBmxPdos, id); };
  struct Span { const char* from; const char* to; bool silent; };
  const std::vector<Span> spans = fsw ? std::vector<Span>{{"nmt.reset", "nmt.start", true}, {"nmt.start", "op.end", false},
                                                          {"nmt.stop", "nmt.start2", true}, {"nmt.start2", "sync.pause", false}}
                                      : std::vector<Span>{{"op.begin", "op.end", false}, {"nodes.stop", "nodes.start", true},
                                                          {"nodes.start", "end", false}};
  std::string summary;
  for (const auto& s : spans) {
    const auto w = window(tr, s.from, s.to);
    if (!w) return fail(fmt::format("phase {} .. {} not reached", s.from, s.to));
    const auto from = nthSyncAfter(cs, w->begin, 2);
    if (!from || *from >= w->end) return fail(fmt::format("no SYNC cycle in {} .. {}", s.from, s.to));
    std::size_t n = 0;
    std::size_t answered = 0, total = 0;
    for (const auto* c : cyclesIn(cs, Window{*from, w->end})) {
      ++total;
      bool any = false;
      for (const auto* f : c->frames) {
        if (isTarget(*f) && isStandardData(f->frame) && isPdo(f->frame.id) && f->t_ns < w->end) {
          ++n;
          any = true;
          if (s.silent) return fail(fmt::format("{} sent {} after {} (PDOs only in Operational)", hex3(f->frame.id), ms(f->t_ns - w->begin), s.from));
        }
      }
      if (any) ++answered;
    }
    if (!s.silent && answered == 0) return fail(fmt::format("no PDO in {} .. {} (Operational)", s.from, s.to));
    summary += fmt::format("{}{}: {} PDOs in {} cycles", summary.empty() ? "" : "; ", s.from, n, total);
  }
  return pass(summary);
}

CheckResult heartbeatState(const Trace& tr, const Rule&) {
  struct Span { const char* from; const char* to; std::uint8_t state; };
  const bool fsw = tr.target == Target::Fsw;
  const std::vector<Span> spans = fsw ? std::vector<Span>{{"nmt.reset", "nmt.start", 0x7F}, {"nmt.start", "op.end", 0x05}, {"nmt.stop", "nmt.start2", 0x04}}
                                      : std::vector<Span>{{"op.begin", "op.end", 0x05}, {"nodes.stop", "nodes.preop", 0x04},
                                                          {"nodes.preop", "nodes.start", 0x7F}};
  const std::uint32_t id = fsw ? 0x710 : 0x711;
  constexpr std::int64_t kGrace_ns = 150'000'000;
  std::string summary;
  for (const auto& s : spans) {
    const auto w = window(tr, s.from, s.to);
    if (!w) return fail(fmt::format("phase {} .. {} not reached", s.from, s.to));
    std::size_t n = 0;
    for (const auto* f : targetFrames(tr, id)) {
      if (!w->contains(f->t_ns) || f->t_ns < w->begin + kGrace_ns) continue;
      if (f->frame.data[0] != s.state) return fail(fmt::format("{} reports 0x{:02X} {} after {} (expected 0x{:02X})", hex3(id), f->frame.data[0], ms(f->t_ns - w->begin), s.from, s.state));
      ++n;
    }
    if (n == 0) return fail(fmt::format("no {} heartbeat in {} .. {} ({}): the state 0x{:02X} is never reported", hex3(id), s.from, s.to, ms(w->end - w->begin), s.state));
    summary += fmt::format("{}0x{:02X} x{}", summary.empty() ? "" : ", ", s.state, n);
  }
  return pass(summary);
}

CheckResult malformedIgnored(const Trace& tr, const Rule&) {
  const auto b = tr.mark("bad.begin");
  const auto e = tr.mark("bad.end");
  if (!b || !e || tr.badFramesSent == 0) return fail("the malformed frames were not sent");
  const auto cs = cycles(tr, syncFromTool(tr));
  std::string counted;
  if (tr.target == Target::Fsw) {
    const auto before = tr.value("canErrors.before");
    const auto after = tr.value("canErrors.after");
    if (!before || !after) return fail("OD 0x2210:6 canErrors could not be read before/after");
    if (*after - *before != tr.badFramesSent) {
      return fail(fmt::format("canErrors went {} -> {} for {} malformed frames", *before, *after, tr.badFramesSent));
    }
    counted = fmt::format(", counted (canErrors {} -> {})", *before, *after);
    std::size_t n = 0;
    for (const auto* c : cyclesIn(cs, Window{*b, *e + 3 * tr.options.period_ns})) {
      const bool answered = std::any_of(c->frames.begin(), c->frames.end(), [](const TraceFrame* f) { return isTarget(*f) && f->frame.id == 0x213; });
      if (!answered && c->end_ns != kFar) return fail(fmt::format("SYNC {} after the malformed frames unanswered", c->counter));
      ++n;
    }
    if (n == 0) return fail("no cycle after the malformed frames");
    return pass(fmt::format("{} malformed frames ignored ({} cycles answered after them){}", tr.badFramesSent, n, counted));
  }
  std::size_t n = 0;
  for (const auto* c : cyclesIn(cs, Window{*b, *e + 1'000'000'000})) {
    ++n;
    const bool mag = std::any_of(c->frames.begin(), c->frames.end(), [](const TraceFrame* f) { return isTarget(*f) && f->frame.id == 0x191; });
    if (!mag) return fail(fmt::format("cycle {} after the malformed frames without magnetometer", c->counter));
  }
  const auto expected = static_cast<std::size_t>((1'000'000'000 + (*e - *b)) / tr.options.period_ns) - 2;
  if (n < expected) return fail(fmt::format("{} SYNC in the second after the malformed frames (expected >= {})", n, expected));
  return pass(fmt::format("{} malformed frames ignored: {} cycles with sensor PDOs followed (not counted on the bus: the plant has no counter object)", tr.badFramesSent, n));
}

CheckResult nmtAddressing(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, syncFromTool(tr));
  if (tr.target == Target::Fsw) {
    const auto w = window(tr, "nmt.other", "nmt.stop");
    if (!w) return fail("NMT to another node was not sent");
    const auto from = nthSyncAfter(cs, w->begin, 2);
    std::size_t n = 0;
    for (const auto* c : cyclesIn(cs, Window{from.value_or(w->end), w->end})) {
      const bool answered = std::any_of(c->frames.begin(), c->frames.end(), [](const TraceFrame* f) { return isTarget(*f) && f->frame.id == 0x213; });
      if (!answered) return fail(fmt::format("SYNC {} unanswered after NMT stop addressed to node 0x11", c->counter));
      ++n;
    }
    if (n == 0) return fail("no cycle after NMT stop to node 0x11");
    return pass(fmt::format("NMT stop to node 0x11 left the ADCS operational ({} cycles answered)", n));
  }
  const auto w = window(tr, "nodes.stop", "nodes.start");
  if (!w) return fail("phase nodes.stop .. nodes.start not reached");
  const auto from = nthSyncAfter(cs, w->begin, 2);
  std::size_t n = 0;
  for (const auto* c : cyclesIn(cs, Window{from.value_or(w->end), w->end})) {
    ++n;
    const bool sun = std::any_of(c->frames.begin(), c->frames.end(), [](const TraceFrame* f) { return isTarget(*f) && f->frame.id == 0x192; });
    if (!sun) return fail(fmt::format("NMT stop addressed to node 0x11 also stopped the sun-sensor node 0x12 (cycle {} without 0x192)", c->counter));
  }
  for (const auto* f : targetFrames(tr, 0x712)) {
    if (w->contains(f->t_ns) && f->frame.data[0] != 0x05) return fail(fmt::format("0x712 reports 0x{:02X} after NMT stop addressed to 0x11", f->frame.data[0]));
  }
  if (n == 0) return fail("no cycle in nodes.stop .. nodes.start");
  return pass(fmt::format("node 0x12 kept its PDOs in {} cycles while 0x11 was stopped", n));
}

CheckResult emcyFormat(const Trace& tr, const Rule&) {
  // docs/icd.md "Emergency": the codes used (CiA 301 emergency error codes), error register = OD 0x1001
  // with bit 6 reserved; CiA 301 (7.2.7.1, error register): the generic-error bit 0 is set whenever an
  // error is signalled, so every code but 0x0000 (error reset) carries it; the ADCS's bytes 3..7:
  // byte 3 its fault code, the rest 0.
  namespace e = p::emcy;
  constexpr std::array kCodes{e::kErrorReset, e::kGeneric, e::kCurrent, e::kVoltage, e::kTemperature, e::kDeviceHardware,
                              e::kDeviceSoftware, e::kAdditionalModules, e::kMonitoring, e::kCanOverrun, e::kCanErrorPassive,
                              e::kHeartbeatError, e::kCanRecoveredBusOff, e::kProtocolError, e::kPdoLengthError,
                              e::kPdoLengthExceeded, e::kRpdoTimeout, e::kExternal, e::kDeviceSpecific};
  const std::uint32_t adcsEmcy = p::emcyCobId(p::NodeId::Adcs);
  std::size_t n = 0;
  for (const auto& f : tr.frames) {
    const auto& fr = f.frame;
    if (!isTarget(f) || !isStandardData(fr) || (fr.id & 0x780u) != 0x080u || fr.id == p::cob::kSync || !producedBy(tr.target, fr.id)) continue;
    if (fr.dlc != 8) continue;  // ICD-001's concern
    ++n;
    const auto code = static_cast<std::uint16_t>(fr.data[0] | (fr.data[1] << 8));
    const std::uint8_t reg = fr.data[2];
    const std::string what = p::formatFrameText(fr);
    if (std::find(kCodes.begin(), kCodes.end(), code) == kCodes.end()) return fail(fmt::format("{}: error code 0x{:04X} is not one the ICD uses", what, code));
    if ((reg & 0x40) != 0) return fail(fmt::format("{}: error register 0x{:02X} has the reserved bit 6 set", what, reg));
    if (code != e::kErrorReset && (reg & e::kRegGeneric) == 0) {
      return fail(fmt::format("{}: error 0x{:04X} with error register 0x{:02X} (generic bit 0 not set)", what, code, reg));
    }
    if (fr.id == adcsEmcy) {
      if (code != e::kErrorReset && fr.data[3] == 0) return fail(fmt::format("{}: no ADCS fault code in byte 3", what));
      if (fr.data[4] != 0 || fr.data[5] != 0 || fr.data[6] != 0 || fr.data[7] != 0) return fail(fmt::format("{}: ADCS bytes 4..7 not 0", what));
    }
  }
  if (n == 0) return skip("no EMCY from the target in the trace: nothing to judge");
  return pass(fmt::format("{} EMCY frame(s): ICD error codes, generic bit set{}", n, tr.target == Target::Fsw ? ", ADCS fault code in byte 3, bytes 4..7 zero" : ""));
}

}  // namespace adcs::bench::conformance::checks
