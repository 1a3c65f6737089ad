// Rules for adcs-plantd (the OBC, sensor and driver nodes): SYNC counter and period, TIME, the sensor
// PDOs of each cycle, the 1 Hz PDOs, NMT master duty, the magnetorquer driver's command timeout
// (docs/icd.md "Time base and cycle association", "Messages"; docs/running.md "Time model and pacing").
#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "check_helpers.hpp"
#include "checks.hpp"

namespace adcs::bench::conformance::checks {
namespace p = adcs::protocol;
using namespace detail;

namespace {
std::size_t countId(const Cycle& c, std::uint32_t id) {
  return static_cast<std::size_t>(std::count_if(c.frames.begin(), c.frames.end(), [id](const TraceFrame* f) {
    return isTarget(*f) && isStandardData(f->frame) && f->frame.id == id;
  }));
}
const TraceFrame* firstId(const Cycle& c, std::uint32_t id) {
  for (const auto* f : c.frames) {
    if (isTarget(*f) && isStandardData(f->frame) && f->frame.id == id) return f;
  }
  return nullptr;
}
std::uint8_t byteOf(const Cycle& c, std::uint32_t id, std::size_t i) {
  const TraceFrame* f = firstId(c, id);
  return f != nullptr ? f->frame.data[i] : std::uint8_t{0};
}
// Cycles in which the plant's nodes are Operational: op.begin .. nodes.stop and from the second SYNC
// after nodes.start; only closed cycles, not the second after the malformed frames (ICD-007's).
std::vector<const Cycle*> liveCycles(const Trace& tr, const std::vector<Cycle>& cs) {
  std::vector<const Cycle*> out;
  const auto a = window(tr, "op.begin", "nodes.stop");
  const auto b = window(tr, "nodes.start", "end");
  const auto bad = tr.mark("bad.begin");
  for (const auto& c : cs) {
    if (c.end_ns == kFar) continue;
    // ICD-007 judges the second after the malformed frames.
    if (bad && c.t_ns >= *bad && c.t_ns < *bad + 1'000'000'000) continue;
    if (a && a->contains(c.t_ns)) out.push_back(&c);
    if (b && b->contains(c.t_ns) && c.t_ns > b->begin + tr.options.period_ns + tr.options.periodTolerance_ns) out.push_back(&c);
  }
  return out;
}
}  // namespace

CheckResult syncSequence(const Trace& tr, const Rule&) {
  const auto syncs = targetFrames(tr, p::cob::kSync);
  if (syncs.size() < 2) return fail(fmt::format("{} SYNC from the target", syncs.size()));
  for (std::size_t i = 0; i < syncs.size(); ++i) {
    const std::uint8_t c = syncs[i]->frame.data[0];
    if (syncs[i]->frame.dlc != 1 || c == 0 || c > 240) return fail(fmt::format("SYNC counter {} (1..240)", c));
    if (i > 0) {
      const std::uint8_t prev = syncs[i - 1]->frame.data[0];
      const std::uint8_t next = prev == 240 ? 1 : static_cast<std::uint8_t>(prev + 1);
      if (c != next) return fail(fmt::format("SYNC {} after {} (expected {})", c, prev, next));
    }
  }
  return pass(fmt::format("{} SYNC, counters in sequence {}..{}", syncs.size(), syncs.front()->frame.data[0], syncs.back()->frame.data[0]));
}

CheckResult syncPeriod(const Trace& tr, const Rule&) {
  const auto syncs = targetFrames(tr, p::cob::kSync);
  if (syncs.size() < 10) return fail(fmt::format("{} SYNC from the target (need 10)", syncs.size()));
  const auto& o = tr.options;
  std::int64_t worst = 0;
  int outside = 0;
  std::string first;
  for (std::size_t i = 1; i < syncs.size(); ++i) {
    const std::int64_t d = syncs[i]->t_ns - syncs[i - 1]->t_ns;
    if (absNs(d - o.period_ns) > o.periodTolerance_ns) {
      if (first.empty()) first = fmt::format("{} before SYNC {}", ms(d), syncs[i]->frame.data[0]);
      if (++outside > o.lateAllowance || d > 3 * o.period_ns) {
        return fail(fmt::format("SYNC interval {} before SYNC {} (expected {} +- {}; {} outside, {} allowed, first {})", ms(d),
                                syncs[i]->frame.data[0], ms(o.period_ns), ms(o.periodTolerance_ns), outside, o.lateAllowance, first));
      }
    }
    worst = std::max(worst, absNs(d - o.period_ns));
  }
  const double mean = static_cast<double>(syncs.back()->t_ns - syncs.front()->t_ns) / static_cast<double>(syncs.size() - 1);
  if (std::abs(mean / static_cast<double>(o.period_ns) - 1.0) > o.meanPeriodTolerance) {
    return fail(fmt::format("mean SYNC interval {:.3f} ms (expected {} within {:.1f} %)", mean * 1e-6, ms(o.period_ns), o.meanPeriodTolerance * 100));
  }
  return pass(fmt::format("{} intervals, mean {:.3f} ms, worst deviation {}{}", syncs.size() - 1, mean * 1e-6, ms(worst),
                          outside ? fmt::format(" ({} beyond the tolerance, {} allowed)", outside, o.lateAllowance) : std::string()));
}

CheckResult timeOfDay(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, false);
  std::vector<std::pair<std::size_t, std::int64_t>> times;  // cycle index, UTC ns carried
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto n = countId(cs[i], p::cob::kTime);
    if (n > 1) return fail(fmt::format("{} TIME frames in cycle {}", n, cs[i].counter));
    if (n == 0) continue;
    const TraceFrame* f = firstId(cs[i], p::cob::kTime);
    // TIME right after the SYNC of its cycle (docs/running.md frame order).
    const auto firstTarget = std::find_if(cs[i].frames.begin(), cs[i].frames.end(), [](const TraceFrame* x) { return isTarget(*x); });
    if (firstTarget == cs[i].frames.end() || *firstTarget != f) return fail(fmt::format("TIME in cycle {} is not the first frame after SYNC", cs[i].counter));
    auto m = decodeOk(*f);
    const auto* t = m ? std::get_if<p::TimeOfDay>(&*m) : nullptr;
    if (!t) return fail("TIME does not decode");
    times.emplace_back(i, p::unixNsFromTimeOfDay(*t));
  }
  if (times.size() < 2) return fail(fmt::format("{} TIME frames (1 Hz)", times.size()));
  for (std::size_t j = 1; j < times.size(); ++j) {
    const auto cyc = times[j].first - times[j - 1].first;
    if (cyc != 10) return fail(fmt::format("TIME {} cycles after the previous one (every 10th SYNC)", cyc));
    const std::int64_t d = times[j].second - times[j - 1].second;
    if (absNs(d - 1'000'000'000) > 1'000'000) return fail(fmt::format("TIME advanced {} in 10 cycles (1000 ms)", ms(d)));
  }
  return pass(fmt::format("{} TIME frames, every 10th SYNC, first after SYNC, advancing 1000 ms", times.size()));
}

CheckResult sensorPdos(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, false);
  const auto live = liveCycles(tr, cs);
  if (live.empty()) return fail("no operational cycle");
  for (const auto* c : live) {
    for (std::uint32_t id : {0x191u, 0x291u, 0x391u, 0x192u, 0x292u, 0x392u}) {
      const auto n = countId(*c, id);
      if (n != 1) return fail(fmt::format("cycle {}: {} x {} (once per SYNC)", c->counter, n, hex3(id)));
      const std::uint8_t k = byteOf(*c, id, id == 0x391 ? 3 : 7);
      if (k != c->counter) return fail(fmt::format("{} in cycle {} carries counter {}", hex3(id), c->counter, k));
    }
  }
  return pass(fmt::format("{} cycles, each with the six 10 Hz sensor PDOs carrying its SYNC counter", live.size()));
}

CheckResult slowPdos(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, false);
  const auto live = liveCycles(tr, cs);
  std::size_t seconds = 0;
  for (const auto* c : live) {
    const bool whole = countId(*c, p::cob::kTime) == 1;
    for (std::uint32_t id : {0x194u, 0x294u, 0x394u, 0x492u, 0x193u}) {
      const auto n = countId(*c, id);
      if (n != (whole ? 1u : 0u)) return fail(fmt::format("cycle {}{}: {} x {} (1 Hz, in the TIME cycle)", c->counter, whole ? " (TIME)" : "", n, hex3(id)));
    }
    if (!whole) continue;
    ++seconds;
    const auto seq = byteOf(*c, 0x194, 7) & 0xF0;
    if ((byteOf(*c, 0x294, 7) & 0xF0) != seq || (byteOf(*c, 0x394, 7) & 0xF0) != seq) {
      return fail(fmt::format("cycle {}: GNSS x/y/z with different fix sequences", c->counter));
    }
    if (byteOf(*c, 0x492, 7) != c->counter) return fail(fmt::format("battery in cycle {} carries counter {}", c->counter, byteOf(*c, 0x492, 7)));
  }
  if (seconds < 2) return fail(fmt::format("{} whole-second cycles seen", seconds));
  return pass(fmt::format("{} whole seconds: GNSS x/y/z (one fix sequence), battery, MTQ status once each", seconds));
}

CheckResult nmtStartAfterBootUp(const Trace& tr, const Rule&) {
  std::string summary;
  for (const char* m : {"adcs.bootup", "adcs.restart"}) {
    const auto t = tr.mark(m);
    // A recording shows the ADCS's restart only if it restarted; its first boot-up only if it starts there.
    if (!t && tr.recorded && std::string_view(m) == "adcs.restart") continue;
    if (!t && tr.recorded) return skip("the log holds no boot-up of the ADCS (0x710 state 0x00): not judged");
    if (!t) return fail(fmt::format("{} not reached", m));
    const std::int64_t limit = std::string_view(m) == "adcs.bootup" ? 20'000'000'000 : 1'000'000'000;
    std::optional<std::int64_t> at;
    for (const auto* f : targetFrames(tr, p::cob::kNmt)) {
      if (f->t_ns <= *t || f->t_ns > *t + limit) continue;
      auto msg = decodeOk(*f);
      const auto* n = msg ? std::get_if<p::NmtCommand>(&*msg) : nullptr;
      if (n && n->command == p::NmtCommandSpecifier::Start && (n->targetNode == 0 || n->targetNode == 0x10)) {
        at = f->t_ns;
        break;
      }
    }
    if (!at) return fail(fmt::format("no NMT start for the ADCS after its boot-up ({})", m));
    summary += fmt::format("{}{}: NMT start after {}", summary.empty() ? "" : "; ", m, ms(*at - *t));
  }
  return pass(summary);
}

CheckResult mtqCommandTimeout(const Trace& tr, const Rule&) {
  const auto b = tr.mark("mtq.skip.begin");
  const auto e = tr.mark("mtq.skip.end");
  const auto lastAnswered = tr.value("mtq.lastAnswered");
  if (!b || !e || !lastAnswered) return fail("the magnetorquer commands were not withheld");
  std::size_t emcys = 0;
  for (const auto* f : targetFrames(tr, 0x093)) {
    auto m = decodeOk(*f);
    const auto* em = m ? std::get_if<p::Emergency>(&*m) : nullptr;
    if (!em) continue;
    if (f->t_ns < *b) return fail(fmt::format("EMCY 0x{:04X} from 0x13 while every SYNC was answered", em->errorCode));
    if (em->errorCode != p::emcy::kRpdoTimeout) return fail(fmt::format("EMCY 0x{:04X} from 0x13 (expected 0x8250 RPDO timeout)", em->errorCode));
    if (f->t_ns <= *e + tr.options.period_ns) ++emcys;
  }
  if (emcys != 1) return fail(fmt::format("{} EMCY 0x8250 for one episode of two unanswered SYNCs (expected exactly 1)", emcys));
  // MTQ status: the first one after the episode reports the timeout and the last applied command, the
  // next one is clear again.
  std::vector<const TraceFrame*> st;
  for (const auto* f : targetFrames(tr, 0x193)) {
    if (f->t_ns > *b) st.push_back(f);
  }
  if (st.size() < 2) return fail(fmt::format("{} MTQ status frames after the episode (need 2)", st.size()));
  if ((st[0]->frame.data[6] & 0x08) == 0) return fail("MTQ status after two unanswered SYNCs without the command-timeout bit");
  if (st[0]->frame.data[7] != *lastAnswered) return fail(fmt::format("MTQ status names SYNC {} as last applied (expected {})", st[0]->frame.data[7], *lastAnswered));
  if ((st[1]->frame.data[6] & 0x08) != 0) return fail("command-timeout bit still set after commands resumed");
  return pass(fmt::format("one EMCY 0x8250, status bit 3 set (last applied SYNC {}) then clear", *lastAnswered));
}

}  // namespace adcs::bench::conformance::checks
