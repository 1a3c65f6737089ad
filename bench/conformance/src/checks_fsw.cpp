// Rules for adcs-fsw: SYNC echo, cycle association, response deadline, telemetry periods, EMCY on SYNC
// loss, SDO probes (docs/icd.md "Time base and cycle association", "Messages", "SDO").
#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "check_helpers.hpp"
#include "checks.hpp"

namespace adcs::bench::conformance::checks {
namespace p = adcs::protocol;
using namespace detail;

namespace {
// Operational cycles of the fsw run: [nmt.start, op.end) and [nmt.start2, sync.pause) (the driver lets
// each cycle be answered before it moves on); a cycle not closed by a next SYNC is left out.
// A recording of a real-time run (passive mode) can hold a cycle the plant cut short: its next SYNC came
// sooner than the response deadline after it (a stalled plant catching up), so the answer lands in the
// next cycle. Neither cycle can judge the fsw; ICD-041 judges the plant for it.
bool cutShort(const Trace& tr, const std::vector<Cycle>& cs, std::size_t i) {
  const auto isShort = [&](std::size_t k) { return cs[k].end_ns != kFar && cs[k].end_ns - cs[k].t_ns < tr.options.deadline_ns; };
  return tr.recorded && (isShort(i) || (i > 0 && isShort(i - 1)));
}

std::vector<Cycle> operationalCycles(const Trace& tr, const std::vector<Cycle>& cs, std::size_t* notJudged = nullptr) {
  std::vector<Cycle> out;
  for (const auto& [a, b] : {std::pair{"nmt.start", "op.end"}, std::pair{"nmt.start2", "sync.pause"}}) {
    const auto w = window(tr, a, b);
    if (!w) continue;
    for (const auto* c : cyclesIn(cs, *w)) {
      if (c->end_ns == kFar) continue;  // the last SYNC of the run: its cycle is not closed
      if (cutShort(tr, cs, static_cast<std::size_t>(c - cs.data()))) {
        if (notJudged != nullptr) ++*notJudged;
        continue;
      }
      // Only what came before the phase ended (+ half a period: the driver marks the end when it has read
      // the cycle's answer, whose receive timestamp can lie a little after that in an emulated guest);
      // the SYNC watchdog's all-off command after sync.pause comes periods later.
      Cycle k = *c;
      const std::int64_t cut = w->end + tr.options.period_ns / 2;
      std::erase_if(k.frames, [&](const TraceFrame* f) { return f->t_ns >= cut; });
      k.end_ns = std::min(k.end_ns, cut);
      out.push_back(std::move(k));
    }
  }
  return out;
}

std::vector<const TraceFrame*> ofId(const Cycle& c, std::uint32_t id) {
  std::vector<const TraceFrame*> out;
  for (const auto* f : c.frames) {
    if (isTarget(*f) && isStandardData(f->frame) && f->frame.id == id) out.push_back(f);
  }
  return out;
}

}  // namespace

CheckResult syncEcho(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, true);
  std::size_t notJudged = 0;
  const auto ops = operationalCycles(tr, cs, &notJudged);
  if (ops.empty()) return fail("no operational cycle");
  for (const Cycle* c = ops.data(); c != ops.data() + ops.size(); ++c) {
    const auto cmds = ofId(*c, p::cob::kMtqCommand);
    if (cmds.empty()) return fail(fmt::format("SYNC {} not answered by 0x213 before the next SYNC", c->counter));
    if (cmds.size() > 1) return fail(fmt::format("SYNC {} answered by {} magnetorquer commands", c->counter, cmds.size()));
    if (cmds.front()->frame.data[7] != c->counter) {
      return fail(fmt::format("0x213 after SYNC {} echoes {}", c->counter, cmds.front()->frame.data[7]));
    }
  }
  return pass(fmt::format("{} SYNC cycles, each answered by one 0x213 echoing its counter{}", ops.size(),
                          notJudged != 0 ? fmt::format(" ({} cycles around a SYNC sooner than the deadline after the previous one not judged)", notJudged) : std::string()));
}

CheckResult telemetryCycle(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, true);
  const auto ops = operationalCycles(tr, cs);
  if (ops.empty()) return fail("no operational cycle");
  for (const Cycle* c = ops.data(); c != ops.data() + ops.size(); ++c) {
    for (std::uint32_t id : {0x290u, 0x390u, 0x490u, 0x1D0u, 0x3D0u}) {
      for (const auto* f : ofId(*c, id)) {
        if (f->frame.data[7] != c->counter) return fail(fmt::format("{} in cycle {} carries counter {}", hex3(id), c->counter, f->frame.data[7]));
      }
    }
    const auto att = ofId(*c, 0x190);
    const auto rate = ofId(*c, 0x290);
    if (!att.empty() && !rate.empty() && att.front()->t_ns > rate.front()->t_ns) {
      return fail(fmt::format("cycle {}: 0x190 after 0x290 (it must precede the rate frame it pairs with)", c->counter));
    }
    if (!att.empty() && !rate.empty()) {
      // 0x190 pairs with the 0x290 "right after it": nothing of the ADCS's 10 Hz set in between.
      const auto a = std::find(c->frames.begin(), c->frames.end(), att.front());
      const auto r = std::find(c->frames.begin(), c->frames.end(), rate.front());
      for (auto it = a + 1; it != r; ++it) {
        if (isTarget(**it) && (*it)->frame.id == 0x213) return fail(fmt::format("cycle {}: 0x213 between 0x190 and 0x290", c->counter));
      }
    }
  }
  return pass(fmt::format("{} cycles: 0x290/0x390/0x490/0x1D0/0x3D0 carry the cycle's SYNC counter, 0x190 precedes 0x290", ops.size()));
}

CheckResult responseDeadline(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, true);
  const auto ops = operationalCycles(tr, cs);
  std::int64_t worst = 0;
  std::size_t n = 0;
  for (const Cycle* c = ops.data(); c != ops.data() + ops.size(); ++c) {
    const auto cmds = ofId(*c, p::cob::kMtqCommand);
    if (cmds.empty()) continue;  // ICD-010's concern
    const std::int64_t lat = cmds.front()->t_ns - c->t_ns;
    if (lat > tr.options.deadline_ns) return fail(fmt::format("0x213 of SYNC {} came {} after it (deadline {})", c->counter, ms(lat), ms(tr.options.deadline_ns)));
    worst = std::max(worst, lat);
    ++n;
  }
  if (n == 0) return fail("no answered cycle");
  return pass(fmt::format("{} commands, latest {} after SYNC (deadline {})", n, ms(worst), ms(tr.options.deadline_ns)));
}

CheckResult telemetryPeriods(const Trace& tr, const Rule&) {
  const auto cs = cycles(tr, true);
  const auto ops = operationalCycles(tr, cs);
  if (ops.empty()) return fail("no operational cycle");
  for (const Cycle* c = ops.data(); c != ops.data() + ops.size(); ++c) {
    for (std::uint32_t id : {0x190u, 0x290u, 0x390u, 0x490u}) {
      const auto n = ofId(*c, id).size();
      if (n != 1) return fail(fmt::format("cycle {}: {} x {} (10 Hz: once per cycle)", c->counter, n, hex3(id)));
    }
  }
  // 1 Hz fault counters and residual dipole: in the main operational span, every 10 cycles.
  const auto w = window(tr, "op.begin", "op.end");
  if (!w) return fail("operational phase not reached");
  std::size_t slow = 0;
  for (std::uint32_t id : {0x1D0u, 0x3D0u}) {
    std::vector<std::int64_t> ts;
    for (const auto* f : targetFrames(tr, id)) {
      if (w->contains(f->t_ns)) ts.push_back(f->t_ns);
    }
    if (ts.size() < 2) return fail(fmt::format("{} x {} in {} (1 Hz)", ts.size(), hex3(id), ms(w->end - w->begin)));
    for (std::size_t i = 1; i < ts.size(); ++i) {
      const std::int64_t d = ts[i] - ts[i - 1];
      if (absNs(d - 1'000'000'000) > tr.options.heartbeatTolerance_ns) return fail(fmt::format("{} interval {} (1 Hz)", hex3(id), ms(d)));
    }
    slow = ts.size();
  }
  return pass(fmt::format("{} cycles with one each of 0x190/0x290/0x390/0x490; {} x 0x1D0 and 0x3D0 at 1 Hz", ops.size(), slow));
}

CheckResult emcySyncLoss(const Trace& tr, const Rule&) {
  // Watchdog on SYNC (docs/running.md "Watchdogs"): magnetorquers commanded off after syncLossPeriods
  // silent periods, EMCY 0x8000 (fault 0x01) after syncStandbyPeriods (the same number when the target
  // has a one-stage watchdog).
  const auto pauseMark = tr.mark("sync.pause");
  const auto resume = tr.mark("sync.resume");
  if (!pauseMark || !resume) return fail("SYNC was not paused");
  // Times count from the last SYNC sent before the pause (the watchdog's own reference).
  std::optional<std::int64_t> pause;
  for (const auto& f : tr.frames) {
    if (f.fromTool && isStandardData(f.frame) && f.frame.id == p::cob::kSync && f.t_ns <= *pauseMark) pause = f.t_ns;
  }
  if (!pause) return fail("no SYNC before the pause");
  // "Within N periods" (docs/reliability.md): at most N periods + tolerance; a watchdog firing before
  // N - 1 periods (- 50 ms) would not be the configured one.
  constexpr std::int64_t kEarly_ns = 50'000'000;
  const auto& o = tr.options;
  const std::int64_t emcyDue = *pause + std::max(o.syncStandbyPeriods, o.syncLossPeriods) * o.period_ns;
  const std::int64_t offDue = *pause + o.syncLossPeriods * o.period_ns;
  std::optional<std::int64_t> emcyAt;
  for (const auto* f : targetFrames(tr, 0x090)) {
    auto m = decodeOk(*f);
    const auto* e = m ? std::get_if<p::Emergency>(&*m) : nullptr;
    if (!e || e->errorCode == p::emcy::kHeartbeatError) continue;  // ICD-035's
    if (f->t_ns < *pause) return fail(fmt::format("EMCY 0x{:04X} before SYNC stopped", e->errorCode));
    if (f->t_ns > *resume) continue;
    if (e->errorCode != p::emcy::kMonitoring || e->manufacturer[0] != 0x01) {
      return fail(fmt::format("EMCY 0x{:04X} fault {} on SYNC loss (expected 0x8000 fault 0x01)", e->errorCode, e->manufacturer[0]));
    }
    if (!emcyAt) emcyAt = f->t_ns;
  }
  if (!emcyAt) return fail(fmt::format("no EMCY within {} of the last SYNC", ms(*resume - *pause)));
  if (*emcyAt < emcyDue - o.period_ns - kEarly_ns || *emcyAt > emcyDue + o.emcyTolerance_ns) {
    return fail(fmt::format("EMCY {} after the last SYNC (expected {} + {})", ms(*emcyAt - *pause), ms(emcyDue - *pause), ms(o.emcyTolerance_ns)));
  }
  std::optional<std::int64_t> offAt;
  for (const auto* f : targetFrames(tr, 0x213)) {
    if (f->t_ns > *pause + o.period_ns / 2 && f->t_ns <= *resume && (f->frame.data[6] & 0x07) == 0) {
      offAt = f->t_ns;
      break;
    }
  }
  if (!offAt) return fail("no all-disabled magnetorquer command after SYNC stopped");
  if (*offAt < offDue - o.period_ns - kEarly_ns || *offAt > offDue + o.emcyTolerance_ns) {
    return fail(fmt::format("magnetorquers commanded off {} after the last SYNC (expected {} + {})", ms(*offAt - *pause), ms(offDue - *pause), ms(o.emcyTolerance_ns)));
  }
  return pass(fmt::format("magnetorquers off {} and EMCY 0x8000 fault 0x01 {} after the last SYNC", ms(*offAt - *pause), ms(*emcyAt - *pause)));
}

CheckResult emcyHeartbeatLoss(const Trace& tr, const Rule&) {
  // The tool never sends the GNSS node's heartbeat (0x714): the ADCS's consumer must report it lost with
  // EMCY 0x8130 (fault 0x02) once its timeout has passed after the first SYNC (docs/running.md; bus time =
  // wall time here, the tool sends SYNC every 100 ms). Needs an adcs-fsw that has not heard 0x714 before.
  std::optional<std::int64_t> firstSync;
  for (const auto& f : tr.frames) {
    if (f.fromTool && isStandardData(f.frame) && f.frame.id == p::cob::kSync) {
      firstSync = f.t_ns;
      break;
    }
  }
  if (!firstSync) return fail("no SYNC was sent");
  const auto& o = tr.options;
  const std::int64_t due = *firstSync + o.heartbeatTimeout_ns;
  for (const auto* f : targetFrames(tr, 0x090)) {
    auto m = decodeOk(*f);
    const auto* e = m ? std::get_if<p::Emergency>(&*m) : nullptr;
    if (!e || e->errorCode != p::emcy::kHeartbeatError) continue;
    if (e->manufacturer[0] != 0x02) return fail(fmt::format("EMCY 0x8130 with fault {} (expected 0x02)", e->manufacturer[0]));
    if (f->t_ns < due - o.period_ns) return fail(fmt::format("EMCY 0x8130 {} after the first SYNC, before the {} consumer time", ms(f->t_ns - *firstSync), ms(o.heartbeatTimeout_ns)));
    if (f->t_ns > due + 1'000'000'000 + o.emcyTolerance_ns) break;
    return pass(fmt::format("EMCY 0x8130 fault 0x02 {} after the first SYNC (consumer time {}, no 0x714 heartbeat)", ms(f->t_ns - *firstSync), ms(o.heartbeatTimeout_ns)));
  }
  return fail(fmt::format("no EMCY 0x8130 within {} + 1 s of the first SYNC although node 0x14 never sent a heartbeat", ms(o.heartbeatTimeout_ns)));
}

CheckResult sdoProbes(const Trace& tr, const Rule& rule) {
  std::size_t n = 0;
  for (const auto& pr : tr.probes) {
    if (pr.rule != rule.id) continue;
    ++n;
    const auto got = [&] {
      switch (pr.outcome) {
        case SdoOutcome::Completed: return std::string("completed");
        case SdoOutcome::Aborted: return fmt::format("abort 0x{:08X}", pr.abortCode);
        case SdoOutcome::NoAnswer: return std::string("no answer");
      }
      return std::string();
    }();
    if (pr.expectNoAnswer) {
      if (pr.outcome != SdoOutcome::NoAnswer) return fail(fmt::format("{}: {} (expected no answer)", pr.what, got));
      continue;
    }
    if (pr.expectAbort) {
      if (pr.outcome != SdoOutcome::Aborted || pr.abortCode != *pr.expectAbort) {
        return fail(fmt::format("{}: {} (expected abort 0x{:08X})", pr.what, got, *pr.expectAbort));
      }
      continue;
    }
    if (pr.outcome != SdoOutcome::Completed) return fail(fmt::format("{}: {} (expected completion)", pr.what, got));
    if (pr.expectData && pr.data != *pr.expectData) {
      return fail(fmt::format("{}: {} bytes read differ from the {} expected", pr.what, pr.data.size(), pr.expectData->size()));
    }
    if (pr.expectSize && (pr.data.size() < pr.expectSize->first || pr.data.size() > pr.expectSize->second)) {
      return fail(fmt::format("{}: {} bytes (declared size {}..{})", pr.what, pr.data.size(), pr.expectSize->first, pr.expectSize->second));
    }
    if (pr.expectIntRange) {
      if (pr.data.empty() || pr.data.size() > 8) return fail(fmt::format("{}: {} bytes is not an integer", pr.what, pr.data.size()));
      std::uint64_t u = 0;
      for (std::size_t i = 0; i < pr.data.size(); ++i) u |= static_cast<std::uint64_t>(pr.data[i]) << (8 * i);
      if (pr.data.size() < 8 && (pr.data.back() & 0x80)) u |= ~std::uint64_t{0} << (8 * pr.data.size());
      const auto v = static_cast<std::int64_t>(u);
      if (v < pr.expectIntRange->first || v > pr.expectIntRange->second) {
        return fail(fmt::format("{}: {} outside [{}, {}]", pr.what, v, pr.expectIntRange->first, pr.expectIntRange->second));
      }
    }
  }
  if (n == 0) return fail("no SDO exchange was run for this rule");
  return pass(fmt::format("{} exchange(s) as expected", n));
}

}  // namespace adcs::bench::conformance::checks
