#include "adcs/bench/tools/replay.hpp"

#include <algorithm>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "adcs/protocol/ids.hpp"
#include "adcs/protocol/transport/candump_log.hpp"

namespace adcs::bench::tools {
namespace p = adcs::protocol;
namespace tr = adcs::protocol::transport;
using Clock = std::chrono::steady_clock;

bool isAdcsFrame(const p::CanFrame& f) {
  if (f.extended || f.error) return false;
  // COB-IDs the ADCS node 0x10 transmits: its TPDOs (also TPDO5..8 at +0x40), EMCY, SDO response, heartbeat;
  // not the ones addressed to it (RPDOs 0x2/3/4/5 + node, SDO request 0x600 + node), which the OBC sends.
  // Plus the magnetorquer command the ADCS sends to the driver (the driver's RPDO1, 0x213).
  if (f.id == p::cob::kMtqCommand) return true;
  const std::uint32_t node = f.id & 0x7Fu;
  if (node != p::toRaw(p::NodeId::Adcs) && node != (p::toRaw(p::NodeId::Adcs) | p::fc::kExtraPdoOffset)) return false;
  const std::uint32_t fcode = f.id & 0x780u;
  return fcode != p::fc::kRpdo1 && fcode != p::fc::kRpdo2 && fcode != p::fc::kRpdo3 && fcode != p::fc::kRpdo4 &&
         fcode != p::fc::kSdoRx && f.id != p::cob::kSync && f.id != p::cob::kNmt;
}

tl::expected<ReplayScript, std::string> loadReplayScript(const std::string& logPath, const std::set<std::uint32_t>& ignore) {
  std::ifstream in(logPath);
  if (!in) return tl::make_unexpected(fmt::format("cannot read {}", logPath));
  tr::CandumpLogReader reader(in);
  ReplayScript s;
  while (auto rec = reader.next()) {
    if (!*rec) return tl::make_unexpected(fmt::format("{}:{}: {}", logPath, rec->error().lineNumber, rec->error().message));
    const LoggedFrame lf{(*rec)->timestamp_ns, (*rec)->frame};
    const bool sync = !lf.frame.extended && !lf.frame.error && lf.frame.id == p::cob::kSync;
    if (sync) s.cycles.emplace_back();
    if (isAdcsFrame(lf.frame)) {
      if (ignore.count(lf.frame.id)) continue;
      if (isAsyncAnswer(lf.frame)) {
        s.asyncExpected.push_back(lf);
      } else if (!s.cycles.empty()) {
        s.cycles.back().expected.push_back(lf);
      }
    } else if (!lf.frame.error) {
      (s.cycles.empty() ? s.preamble : s.cycles.back().played).push_back(lf);
    }
  }
  if (s.cycles.empty()) return tl::make_unexpected(fmt::format("{}: no SYNC frame, nothing to replay", logPath));
  return s;
}

bool isAsyncAnswer(const p::CanFrame& f) {
  // SDO responses and EMCY do not echo a SYNC; which cycle they fall into depends on scheduling.
  return f.id == p::cob::kAdcsSdoResponse || f.id == p::emcyCobId(p::NodeId::Adcs);
}

namespace {
using PerId = std::map<std::uint32_t, std::vector<p::CanFrame>>;

PerId byId(const std::vector<p::CanFrame>& v) {
  PerId m;
  for (const auto& f : v) m[f.id].push_back(f);
  return m;
}

void compareCycle(std::size_t k, const std::vector<p::CanFrame>& expected, const std::vector<p::CanFrame>& got,
                  ReplayResult& r, const ReplayOptions& o) {
  const PerId e = byId(expected);
  const PerId g = byId(got);
  bool same = true;
  auto report = [&](std::uint32_t id, std::string what) {
    same = false;
    ++r.mismatchesById[id];
    if (r.mismatches.size() < o.maxReported) r.mismatches.push_back({k, std::move(what)});
  };
  std::set<std::uint32_t> ids;
  for (const auto& [id, _] : e) ids.insert(id);
  for (const auto& [id, _] : g) ids.insert(id);
  static const std::vector<p::CanFrame> kNone;
  for (const std::uint32_t id : ids) {
    const auto& ev = e.count(id) ? e.at(id) : kNone;
    const auto& gv = g.count(id) ? g.at(id) : kNone;
    const std::size_t n = std::max(ev.size(), gv.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (i >= gv.size()) {
        report(id, fmt::format("missing {}", tr::formatFrame(ev[i])));
      } else if (i >= ev.size()) {
        report(id, fmt::format("extra {}", tr::formatFrame(gv[i])));
      } else if (!(ev[i] == gv[i])) {
        report(id, fmt::format("expected {}, got {}", tr::formatFrame(ev[i]), tr::formatFrame(gv[i])));
      }
    }
  }
  if (same) ++r.matchingCycles;
}
}  // namespace

ReplayResult runReplay(const ReplayScript& script, tr::Bus& bus, const ReplayOptions& o) {
  ReplayResult r;
  const auto wallStart = Clock::now();
  const std::int64_t t0 = script.preamble.empty() ? script.cycles.front().played.front().timestamp_ns
                                                  : script.preamble.front().timestamp_ns;
  auto at = [&](std::int64_t ts) { return wallStart + std::chrono::nanoseconds(ts - t0); };
  auto sendFrame = [&](const LoggedFrame& f) {
    if (o.pacing == ReplayPacing::Log) std::this_thread::sleep_until(at(f.timestamp_ns));
    (void)bus.send(f.frame);  // a failed send shows up as missing answers
  };
  std::vector<p::CanFrame> asyncGot;
  auto receiveUntil = [&](Clock::time_point deadline, std::vector<p::CanFrame>& got, std::size_t wanted) {
    while (true) {
      const auto now = Clock::now();
      const auto left = now < deadline ? deadline - now : Clock::duration::zero();
      auto f = bus.receive(std::chrono::duration_cast<std::chrono::nanoseconds>(left));
      if (!f || !*f) return false;  // timeout (or a receive error)
      const auto& fr = (*f)->frame;
      if (isAdcsFrame(fr) && !o.ignore.count(fr.id)) {
        ++r.receivedFrames;
        if (isAsyncAnswer(fr)) {
          asyncGot.push_back(fr);
          continue;
        }
        got.push_back(fr);
        if (wanted && got.size() >= wanted) return true;
      }
    }
  };
  for (const auto& f : script.preamble) sendFrame(f);
  {
    std::vector<p::CanFrame> boot;  // answers to the preamble (boot-up, NMT) are not compared
    receiveUntil(Clock::now() + std::chrono::milliseconds(o.pacing == ReplayPacing::Answer ? 50 : 0), boot, 0);
  }
  const std::size_t n = o.maxCycles ? std::min(o.maxCycles, script.cycles.size()) : script.cycles.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& c = script.cycles[k];
    for (const auto& f : c.played) sendFrame(f);
    std::vector<p::CanFrame> got;
    std::vector<p::CanFrame> expected;
    for (const auto& f : c.expected) expected.push_back(f.frame);
    r.expectedFrames += expected.size();
    if (o.pacing == ReplayPacing::Answer) {
      if (!expected.empty() && !receiveUntil(Clock::now() + o.timeout, got, expected.size())) ++r.timeouts;
      receiveUntil(Clock::now(), got, 0);  // extras already queued
    } else {
      const auto end = k + 1 < script.cycles.size() ? at(script.cycles[k + 1].played.front().timestamp_ns)
                                                    : Clock::now() + o.timeout;
      receiveUntil(end, got, 0);
    }
    ++r.cycles;
    compareCycle(k, expected, got, r, o);
  }
  // SDO responses and EMCY: compared as one sequence over the whole replay (a response may land in the
  // cycle after its request). Wait for the outstanding ones, then compare.
  std::vector<p::CanFrame> asyncExpected;
  for (const auto& f : script.asyncExpected) {
    if (n == script.cycles.size() || f.timestamp_ns < script.cycles[n].played.front().timestamp_ns) asyncExpected.push_back(f.frame);
  }
  r.expectedFrames += asyncExpected.size();
  const auto asyncDeadline = Clock::now() + o.timeout;
  while (asyncGot.size() < asyncExpected.size()) {
    std::vector<p::CanFrame> sink;
    if (!receiveUntil(asyncDeadline, sink, 1) && Clock::now() >= asyncDeadline) break;
  }
  const std::size_t before = r.matchingCycles;
  compareCycle(kAsyncCycle, asyncExpected, asyncGot, r, o);
  r.asyncMatch = r.matchingCycles > before;
  r.matchingCycles = before;
  r.wall_s = std::chrono::duration<double>(Clock::now() - wallStart).count();
  return r;
}

std::string formatReplay(const ReplayResult& r) {
  std::string out = fmt::format(
      "replay: {} cycles, {} matching, {} with a mismatch; {} frames expected, {} received; {} answer timeouts; "
      "{:.2f} s wall\n",
      r.cycles, r.matchingCycles, r.cycles - r.matchingCycles, r.expectedFrames, r.receivedFrames, r.timeouts, r.wall_s);
  for (const auto& [id, n] : r.mismatchesById) out += fmt::format("  {:03X}: {} mismatching frames\n", id, n);
  for (const auto& m : r.mismatches) {
    out += m.cycle == kAsyncCycle ? fmt::format("  SDO/EMCY sequence: {}\n", m.what) : fmt::format("  cycle {}: {}\n", m.cycle, m.what);
  }
  out += r.ok() ? "replay: PASS (answers identical to the recording)\n" : "replay: FAIL\n";
  return out;
}

}  // namespace adcs::bench::tools
