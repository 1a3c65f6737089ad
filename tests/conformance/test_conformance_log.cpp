// Passive mode of the conformance suite (bench/conformance/log_trace.hpp): a synthetic two-party bus.log
// built with the codec the way adcs-bench run records one (boot-ups, the OBC's NMT start, then per cycle
// SYNC, TIME + 1 Hz PDOs every 10th, the six sensor PDOs, heartbeats, the ADCS's telemetry and 0x213),
// judged by the same rules as a live run. The ICD-conform log passes every rule a log can show; each
// mutation that violates one passive rule fails exactly that rule; the stimulus rules are SKIP; the timing
// rules are SKIP on a lock-step log and judged on a real-time one; bad logs give an error, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <unistd.h>

#include "adcs/bench/conformance/log_trace.hpp"
#include "adcs/bench/conformance/report.hpp"
#include "adcs/bench/conformance/rules.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"

namespace {
namespace c = adcs::bench::conformance;
namespace p = adcs::protocol;
namespace fs = std::filesystem;

constexpr std::int64_t kMs = 1'000'000;

struct Line {
  std::int64_t t_ns = 0;
  p::CanFrame frame;
  int cycle = -1;  // -1: before the first SYNC
};
using Log = std::vector<Line>;

constexpr int kStoppedTag = 100'000;  // Line::cycle of the frames after the cycles (Stopped, Pre-operational)
constexpr int kPreOpTag = 200'000;

std::uint8_t defaultCounter(int i) { return static_cast<std::uint8_t>(i % 240 + 1); }

// An ICD-conform recording of `cycles` control cycles. Lock-step: every frame of a cycle at its SYNC's
// bus time (as adcs-plantd logs it); real time: the plant's frames 0.05 ms apart after SYNC, the ADCS's
// from 2 ms on. One well-formed EMCY each (ADCS 0x8130 fault 0x02 in cycle 40, MTQ 0x8250 in cycle 50), so
// ICD-036 is judged.
Log conformLog(int cycles, bool realtime, const std::function<std::uint8_t(int)>& counter = defaultCounter) {
  const std::int64_t t0 = 1'688'256'000'000'000'000;
  Log log;
  auto add = [&](std::int64_t t, const p::CanFrame& f, int cycle) { log.push_back({t, f, cycle}); };
  for (p::NodeId n : {p::NodeId::Adcs, p::NodeId::Obc, p::NodeId::Bmx160, p::NodeId::SunEps, p::NodeId::Mtq, p::NodeId::Gnss}) {
    add(t0, p::encode(p::Heartbeat{n, p::NmtState::BootUp}), -1);
  }
  add(t0, p::encode(p::NmtCommand{p::NmtCommandSpecifier::Start, 0}), -1);
  for (int i = 0; i < cycles; ++i) {
    const std::int64_t ts = t0 + (realtime ? 800'000 : 0) + i * 100 * kMs;
    std::int64_t plant = ts, fsw = ts + (realtime ? 2 * kMs : 0);
    const auto pl = [&](const p::CanFrame& f) { add(plant, f, i); plant += realtime ? 50'000 : 0; };
    const auto fs_ = [&](const p::CanFrame& f) { add(fsw, f, i); fsw += realtime ? 50'000 : 0; };
    const std::uint8_t k = counter(i);
    const bool whole = i % 10 == 0;
    pl(p::encode(p::Sync{k}));
    if (whole) {
      pl(p::encode(p::timeOfDayFromUnix_ns(t0 + i * 100 * kMs)));
      p::GnssFix fix;
      fix.r_E_m = {7.0e6, 0.0, 0.0};
      fix.v_E_mps = {0.0, 7.5e3, 0.0};
      fix.fixValid = true;
      fix.fixSequence = static_cast<std::uint8_t>((i / 10) % 16);
      for (const auto& a : p::splitGnssFix(fix)) pl(p::encode(a));
      p::BatteryState b;
      b.voltage_V = 8.0;
      b.stateOfCharge = 0.8;
      b.flags.valid = true;
      b.syncCounter = k;
      pl(p::encode(b));
    }
    p::MagnetometerSample m;
    m.magField_S_T = {2e-5, -1e-5, 3e-5};
    m.syncCounter = k;
    pl(p::encode(m));
    p::GyroSample g;
    g.syncCounter = k;
    pl(p::encode(g));
    p::ImuTemperature temp;
    temp.syncCounter = k;
    pl(p::encode(temp));
    p::SunSensorSample sun;
    sun.syncCounter = k;
    for (auto& cur : sun.current) cur = 0.0;
    for (const auto& grp : p::splitSunSensor(sun)) pl(p::encode(grp));
    if (whole) {
      for (p::NodeId n : {p::NodeId::Obc, p::NodeId::Bmx160, p::NodeId::SunEps, p::NodeId::Mtq, p::NodeId::Gnss}) {
        pl(p::encode(p::Heartbeat{n, p::NmtState::Operational}));
      }
      p::MtqStatus st;
      st.syncCounter = i == 0 ? k : counter(i - 1);
      pl(p::encode(st));
    }
    if (i == 50) pl(p::encode(p::Emergency{p::NodeId::Mtq, p::emcy::kRpdoTimeout, p::emcy::kRegGeneric | p::emcy::kRegCommunication, {}}));
    if (whole) fs_(p::encode(p::Heartbeat{p::NodeId::Adcs, p::NmtState::Operational}));
    if (i == 40) fs_(p::encode(p::Emergency{p::NodeId::Adcs, p::emcy::kHeartbeatError, 0x11, {0x02, 0, 0, 0, 0}}));
    fs_(p::encode(p::AdcsAttitudeEstimate{}));
    p::AdcsRateEstimate r;
    r.syncCounter = k;
    fs_(p::encode(r));
    p::AdcsGyroBias bias;
    bias.syncCounter = k;
    fs_(p::encode(bias));
    p::AdcsAttitudeError err;
    err.syncCounter = k;
    fs_(p::encode(err));
    if (whole) {
      p::AdcsFaultCounters fc;
      fc.syncCounter = k;
      fs_(p::encode(fc));
      p::AdcsResidualDipole rd;
      rd.syncCounter = k;
      fs_(p::encode(rd));
    }
    p::MtqCommand cmd;
    cmd.syncCounter = k;
    cmd.enabled = {true, true, true};
    fs_(p::encode(cmd));
  }
  // Then every node Stopped for 2 s and Pre-operational for 2 s, no SYNC (CiA 301: the heartbeat timer
  // runs on), so ICD-050/051 are judged: NMT stop / enter pre-operational to all, two heartbeats of each
  // node in each state (tagged as "cycles" kStoppedTag/kPreOpTag + 0, 1).
  const std::int64_t tEnd = t0 + cycles * 100 * kMs;
  add(tEnd, p::encode(p::NmtCommand{p::NmtCommandSpecifier::Stop, 0}), kStoppedTag - 1);
  for (int j = 0; j < 2; ++j) {
    for (p::NodeId n : {p::NodeId::Adcs, p::NodeId::Bmx160, p::NodeId::SunEps, p::NodeId::Mtq, p::NodeId::Gnss}) {
      add(tEnd + (j + 1) * 1000 * kMs, p::encode(p::Heartbeat{n, p::NmtState::Stopped}), kStoppedTag + j);
    }
  }
  add(tEnd + 2050 * kMs, p::encode(p::NmtCommand{p::NmtCommandSpecifier::EnterPreOperational, 0}), kPreOpTag - 1);
  for (int j = 0; j < 2; ++j) {
    for (p::NodeId n : {p::NodeId::Adcs, p::NodeId::Bmx160, p::NodeId::SunEps, p::NodeId::Mtq, p::NodeId::Gnss}) {
      add(tEnd + (j + 3) * 1000 * kMs, p::encode(p::Heartbeat{n, p::NmtState::PreOperational}), kPreOpTag + j);
    }
  }
  return log;
}

std::string text(const Log& log) {
  std::string s;
  for (const auto& l : log) s += p::formatCandumpLine(l.frame, l.t_ns, "udp") + "\n";
  return s;
}

// The line of `id` in cycle `cycle` (the first one).
Log::iterator at(Log& log, std::uint32_t id, int cycle) {
  const auto it = std::find_if(log.begin(), log.end(), [&](const Line& l) { return l.frame.id == id && l.cycle == cycle; });
  EXPECT_NE(it, log.end()) << std::hex << id << " in cycle " << std::dec << cycle;
  return it;
}
void insertAfter(Log& log, std::uint32_t id, int cycle, const p::CanFrame& f) {
  auto it = at(log, id, cycle);
  const Line l{it->t_ns, f, cycle};
  log.insert(it + 1, l);
}

std::vector<c::RuleResult> judge(const Log& log, c::Target target, std::optional<c::LogClock> clock) {
  c::LogTraceOptions o;
  o.target = target;
  o.clock = clock;
  auto t = c::traceFromLogText(text(log), "test.log", o);
  EXPECT_TRUE(t.has_value()) << t.error();
  if (!t) return {};
  return c::evaluate(*t);
}

std::set<std::string> withVerdict(const std::vector<c::RuleResult>& res, c::Verdict v) {
  std::set<std::string> out;
  for (const auto& r : res) {
    if (r.verdict == v) out.insert(std::string(r.rule->id));
  }
  return out;
}
std::string table(const std::vector<c::RuleResult>& res) { return res.empty() ? "" : c::formatTable(res[0].rule->fsw ? c::Target::Fsw : c::Target::Plant, "test.log", res); }

const c::RuleResult& result(const std::vector<c::RuleResult>& res, std::string_view id) {
  const auto it = std::find_if(res.begin(), res.end(), [&](const c::RuleResult& r) { return r.rule->id == id; });
  EXPECT_NE(it, res.end()) << id;
  return *it;
}

constexpr int kCycles = 250;  // 25 s: the SYNC counter wraps 240 -> 1

TEST(ConformanceLog, ConformLockstepLogPassesEveryRuleALogCanShow) {
  const Log log = conformLog(kCycles, false);
  for (c::Target target : {c::Target::Fsw, c::Target::Plant}) {
    const auto res = judge(log, target, c::LogClock::Lockstep);
    ASSERT_EQ(res.size(), c::rulesFor(target).size());
    for (const auto& r : res) {
      SCOPED_TRACE(std::string(r.rule->id) + " " + r.detail);
      switch (r.rule->passive) {
        case c::Passive::Judged: EXPECT_EQ(r.verdict, c::Verdict::Pass); break;
        case c::Passive::RealTime:
          EXPECT_EQ(r.verdict, c::Verdict::Skip);
          EXPECT_NE(r.detail.find("lock-step"), std::string::npos);
          break;
        case c::Passive::Live:
          EXPECT_EQ(r.verdict, c::Verdict::Skip);
          EXPECT_NE(r.detail.find("needs a live target"), std::string::npos);
          break;
      }
    }
    EXPECT_TRUE(c::summarize(res).ok()) << table(res);
  }
}

TEST(ConformanceLog, RealtimeLogHasItsTimingRulesJudged) {
  const Log log = conformLog(kCycles, true);
  for (c::Target target : {c::Target::Fsw, c::Target::Plant}) {
    const auto res = judge(log, target, c::LogClock::Realtime);
    for (const auto& r : res) {
      SCOPED_TRACE(std::string(r.rule->id) + " " + r.detail);
      EXPECT_EQ(r.verdict, r.rule->passive == c::Passive::Live ? c::Verdict::Skip : c::Verdict::Pass);
    }
  }
  // Clock unknown (no metrics.json, no --clock): the timing rules are not judged, and the reason says how.
  const auto res = judge(log, c::Target::Fsw, std::nullopt);
  EXPECT_EQ(result(res, "ICD-012").verdict, c::Verdict::Skip);
  EXPECT_NE(result(res, "ICD-012").detail.find("--clock realtime"), std::string::npos);
}

struct Violation {
  c::Target target;
  const char* rule;
  bool realtime;
  std::function<void(Log&)> mutate;
  std::function<std::uint8_t(int)> counter = defaultCounter;
};

TEST(ConformanceLog, EachViolationFailsExactlyItsRule) {
  using T = c::Target;
  const std::vector<Violation> cases{
      {T::Fsw, "ICD-001", false, [](Log& l) { insertAfter(l, 0x213, 5, p::CanFrame{0x690, false, false, false, 1, {}}); }},
      {T::Fsw, "ICD-002", false, [](Log& l) { auto& d = at(l, 0x290, 5)->frame.data; d[6] = static_cast<std::uint8_t>((d[6] & 0xF8) | 0x05); }},
      {T::Fsw, "ICD-004", false, [](Log& l) { insertAfter(l, 0x213, 20, p::encode(p::Heartbeat{p::NodeId::Adcs, p::NmtState::BootUp})); }},
      {T::Fsw, "ICD-010", false, [](Log& l) { at(l, 0x213, 5)->frame.data[7] = 7; }},
      {T::Fsw, "ICD-011", false, [](Log& l) { at(l, 0x390, 5)->frame.data[7] = 7; }},
      {T::Fsw, "ICD-036", false, [](Log& l) { at(l, 0x090, 40)->frame.data[5] = 0x5A; }},
      {T::Fsw, "ICD-003", true, [](Log& l) { at(l, 0x710, 30)->t_ns -= 300 * kMs; }},
      {T::Fsw, "ICD-012", true, [](Log& l) { at(l, 0x213, 5)->t_ns += 70 * kMs; }},
      {T::Fsw, "ICD-013", true, [](Log& l) { l.erase(at(l, 0x1D0, 30)); }},
      {T::Plant, "ICD-001", false, [](Log& l) { insertAfter(l, 0x392, 5, p::CanFrame{0x6FF, false, false, false, 1, {}}); }},
      {T::Plant, "ICD-002", false, [](Log& l) { auto& d = at(l, 0x191, 5)->frame.data; d[0] = 0x00, d[1] = 0x80; }},
      {T::Plant, "ICD-004", false, [](Log& l) { insertAfter(l, 0x392, 20, p::encode(p::Heartbeat{p::NodeId::Bmx160, p::NmtState::BootUp})); }},
      {T::Plant, "ICD-036", false, [](Log& l) { at(l, 0x093, 50)->frame.data[2] = 0x10; }},
      {T::Plant, "ICD-040", false, [](Log&) {}, [](int i) { return static_cast<std::uint8_t>(i < 30 ? i + 1 : i + 2); }},
      {T::Plant, "ICD-042", false,
       [](Log& l) {
         auto it = at(l, 0x100, 20);
         p::TimeOfDay t = p::timeOfDayFromUnix_ns(1'688'256'002'100'000'000);
         it->frame = p::encode(t);
       }},
      {T::Plant, "ICD-043", false, [](Log& l) { l.erase(at(l, 0x192, 5)); }},
      {T::Plant, "ICD-044", false, [](Log& l) { l.erase(at(l, 0x492, 20)); }},
      {T::Plant, "ICD-045", false, [](Log& l) { l.erase(at(l, 0x000, -1)); }},
      {T::Plant, "ICD-003", true, [](Log& l) { at(l, 0x711, 30)->t_ns -= 300 * kMs; }},
      {T::Fsw, "ICD-050", true, [](Log& l) { at(l, 0x710, kPreOpTag + 1)->t_ns -= 300 * kMs; }},
      {T::Fsw, "ICD-051", true, [](Log& l) { at(l, 0x710, kStoppedTag + 1)->t_ns += 300 * kMs; }},
      {T::Plant, "ICD-050", true, [](Log& l) { at(l, 0x712, kPreOpTag + 1)->t_ns -= 300 * kMs; }},
      {T::Plant, "ICD-051", true, [](Log& l) { at(l, 0x714, kStoppedTag + 1)->t_ns += 300 * kMs; }},
      {T::Plant, "ICD-041", true,
       [](Log& l) {
         for (auto& x : l) {
           if (x.cycle >= 25) x.t_ns += 70 * kMs;
         }
       }},
  };
  std::set<std::pair<int, std::string>> covered;
  for (const auto& v : cases) {
    SCOPED_TRACE(std::string(c::toString(v.target)) + " " + v.rule);
    Log log = conformLog(kCycles, v.realtime, v.counter);
    v.mutate(log);
    const auto res = judge(log, v.target, v.realtime ? c::LogClock::Realtime : c::LogClock::Lockstep);
    EXPECT_EQ(withVerdict(res, c::Verdict::Fail), std::set<std::string>{v.rule}) << table(res);
    covered.insert({static_cast<int>(v.target), v.rule});
  }
  // Every rule a log can judge has its violation above.
  for (c::Target target : {c::Target::Fsw, c::Target::Plant}) {
    for (const c::Rule* r : c::rulesFor(target)) {
      if (r->passive != c::Passive::Live) {
        EXPECT_TRUE(covered.contains({static_cast<int>(target), std::string(r->id)})) << r->id;
      }
    }
  }
}

TEST(ConformanceLog, TimingViolationOnALockstepLogIsSkippedNotPassed) {
  Log log = conformLog(kCycles, false);
  for (auto& x : log) {
    if (x.cycle >= 25) x.t_ns += 70 * kMs;  // a 170 ms SYNC interval
    if (x.cycle == 5 && x.frame.id == 0x213) x.t_ns += 70 * kMs;
  }
  const auto lock = judge(log, c::Target::Plant, c::LogClock::Lockstep);
  EXPECT_EQ(result(lock, "ICD-041").verdict, c::Verdict::Skip);
  EXPECT_TRUE(c::summarize(lock).ok());
  const auto rt = judge(log, c::Target::Plant, c::LogClock::Realtime);
  EXPECT_EQ(result(rt, "ICD-041").verdict, c::Verdict::Fail);
  EXPECT_EQ(result(judge(log, c::Target::Fsw, c::LogClock::Realtime), "ICD-012").verdict, c::Verdict::Fail);
}

TEST(ConformanceLog, CyclesThePlantCutShortDoNotJudgeTheFsw) {
  // A stalled plant catching up: SYNC 31 1 ms after SYNC 30, so the fsw's answer to 30 lands after 31
  // (seen in a genuine real-time run on the loaded host). The plant fails ICD-041 for it; the fsw is not
  // judged on those two cycles.
  Log log = conformLog(kCycles, true);
  for (auto& x : log) {
    if (x.cycle >= 31) x.t_ns -= 99'000'000;  // 1 ms after SYNC 30: its sensor frames are out, its answer (+2 ms) not
  }
  std::stable_sort(log.begin(), log.end(), [](const Line& a, const Line& b) { return a.t_ns < b.t_ns; });
  const auto fsw = judge(log, c::Target::Fsw, c::LogClock::Realtime);
  EXPECT_TRUE(withVerdict(fsw, c::Verdict::Fail).empty()) << table(fsw);
  EXPECT_NE(result(fsw, "ICD-010").detail.find("2 cycles around a SYNC sooner than the deadline"), std::string::npos) << table(fsw);
  EXPECT_EQ(withVerdict(judge(log, c::Target::Plant, c::LogClock::Realtime), c::Verdict::Fail), std::set<std::string>{"ICD-041"});
}

TEST(ConformanceLog, ABootUpAfterAnNmtResetIsNoViolation) {
  // The OBC resets the ADCS (NMT reset node 0x81 to 0x10) in cycle 20: its second boot-up is due, and
  // the plant has to start it again (ICD-045's restart clause).
  Log log = conformLog(kCycles, false);
  insertAfter(log, 0x392, 20, p::encode(p::NmtCommand{p::NmtCommandSpecifier::ResetNode, 0x10}));
  insertAfter(log, 0x213, 20, p::encode(p::Heartbeat{p::NodeId::Adcs, p::NmtState::BootUp}));
  const auto fsw = judge(log, c::Target::Fsw, c::LogClock::Lockstep);
  EXPECT_EQ(result(fsw, "ICD-004").verdict, c::Verdict::Pass) << table(fsw);
  EXPECT_NE(result(fsw, "ICD-004").detail.find("again after 1 NMT reset"), std::string::npos);
  auto plant = judge(log, c::Target::Plant, c::LogClock::Lockstep);
  EXPECT_EQ(withVerdict(plant, c::Verdict::Fail), std::set<std::string>{"ICD-045"}) << table(plant);  // no NMT start after it
  insertAfter(log, 0x213, 20, p::encode(p::NmtCommand{p::NmtCommandSpecifier::Start, 0x10}));
  plant = judge(log, c::Target::Plant, c::LogClock::Lockstep);
  EXPECT_EQ(result(plant, "ICD-045").verdict, c::Verdict::Pass) << table(plant);
}

TEST(ConformanceLog, UnknownAndMalformedFramesAreCounted) {
  Log log = conformLog(60, false);
  insertAfter(log, 0x392, 5, p::CanFrame{0x6FF, false, false, false, 1, {}});       // unknown COB-ID
  insertAfter(log, 0x392, 6, p::CanFrame{0x191, true, false, false, 8, {}});        // 29-bit alias
  insertAfter(log, 0x392, 7, p::CanFrame{0x191, false, false, false, 4, {}});       // short DLC
  insertAfter(log, 0x213, 8, p::CanFrame{0x213, false, true, false, 0, {}});        // RTR
  auto bad = at(log, 0x290, 9)->frame;
  bad.data[6] = 0x07;  // mode 7: undecodable
  insertAfter(log, 0x213, 9, bad);
  c::LogTraceOptions o;
  o.target = c::Target::Fsw;
  auto t = c::traceFromLogText(text(log), "x.log", o);
  ASSERT_TRUE(t.has_value()) << t.error();
  const auto n = c::logCounts(*t);
  EXPECT_EQ(n.frames, static_cast<std::int64_t>(log.size()));
  EXPECT_EQ(n.unknownId, 1);
  EXPECT_EQ(n.malformed, 3);
  EXPECT_EQ(n.undecodable, 1);
  const std::string summary = c::formatLogSummary(*t);
  EXPECT_NE(summary.find("1 with an unknown COB-ID, 3 malformed"), std::string::npos) << summary;
  // The RTR 0x213 and the undecodable 0x290 are the fsw's: ICD-001 and ICD-002 fail on them.
  const auto res = c::evaluate(*t);
  EXPECT_EQ(result(res, "ICD-001").verdict, c::Verdict::Fail);
  EXPECT_EQ(result(res, "ICD-002").verdict, c::Verdict::Fail);
}

TEST(ConformanceLog, BootUpAndNmtStartAreJudgedOnlyOnALogFromBoot) {
  Log log = conformLog(60, false);
  std::erase_if(log, [](const Line& l) { return l.cycle < 12; });  // the recording began 1.2 s late
  for (c::Target target : {c::Target::Fsw, c::Target::Plant}) {
    const auto res = judge(log, target, c::LogClock::Lockstep);
    EXPECT_EQ(result(res, "ICD-004").verdict, c::Verdict::Skip) << table(res);
    EXPECT_NE(result(res, "ICD-004").detail.find("does not start at the"), std::string::npos);
    EXPECT_TRUE(c::summarize(res).ok()) << table(res);
  }
  EXPECT_EQ(result(judge(log, c::Target::Plant, c::LogClock::Lockstep), "ICD-045").verdict, c::Verdict::Skip);
  // Without an EMCY in the log ICD-036 has nothing to judge.
  EXPECT_EQ(result(judge(conformLog(30, false), c::Target::Fsw, c::LogClock::Lockstep), "ICD-036").verdict, c::Verdict::Skip);
}

TEST(ConformanceLog, BadLogsGiveAnErrorNamingTheLine) {
  c::LogTraceOptions o;
  const std::string good = text(conformLog(3, false));
  const auto err = [&](const std::string& s) {
    auto t = c::traceFromLogText(s, "bus.log", o);
    EXPECT_FALSE(t.has_value());
    return t ? std::string() : t.error();
  };
  EXPECT_NE(err("").find("bus.log: no frame"), std::string::npos);
  EXPECT_NE(err("\n  \n# only a comment\n").find("no frame"), std::string::npos);
  // Truncated in the middle of the last frame, as a killed recorder leaves it.
  const std::string cut = good.substr(0, good.size() - 12);
  const auto lines = static_cast<std::size_t>(std::count(cut.begin(), cut.end(), '\n')) + 1;
  const std::string e1 = err(cut);
  EXPECT_NE(e1.find("bus.log:" + std::to_string(lines) + ":"), std::string::npos) << e1;
  EXPECT_NE(e1.find("truncated"), std::string::npos) << e1;
  EXPECT_NE(err(good + "garbage here\n").find("no \"(seconds.fraction)\" timestamp"), std::string::npos);
  EXPECT_NE(err("191#0102030405060708\n").find("bus.log:1: not a candump -L line: no"), std::string::npos);
  EXPECT_NE(err("(1.5) udp 191#01020304050607080910\n").find("bus.log:1: not a candump -L line (bad_data)"), std::string::npos)
      << err("(1.5) udp 191#01020304050607080910\n");
  EXPECT_NE(err("(12x.5) udp 191#00\n").find("timestamp"), std::string::npos);
  // Random bytes (no NUL) never crash the reader.
  std::string noise;
  std::uint32_t x = 12345;
  for (int i = 0; i < 20000; ++i) {
    x = x * 1103515245u + 12345u;
    noise += static_cast<char>(1 + (x >> 16) % 255);
  }
  (void)c::traceFromLogText(noise, "noise", o);
  (void)c::traceFromLogText("(" + noise, "noise", o);
  // Files: missing, a directory, binary.
  const fs::path dir = fs::temp_directory_path() / ("adcs_conf_log_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_NE(c::traceFromLogFile((dir / "none.log").string(), o).error().find("cannot read"), std::string::npos);
  EXPECT_NE(c::traceFromLogFile(dir.string(), o).error().find("a directory"), std::string::npos);
  std::ofstream(dir / "bin.log", std::ios::binary) << std::string("(1.0) udp 080#01\n\0\x01\x02", 20);
  EXPECT_NE(c::traceFromLogFile((dir / "bin.log").string(), o).error().find("binary"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ConformanceLog, ClockComesFromTheRunDirectoryUnlessGiven) {
  const fs::path dir = fs::temp_directory_path() / ("adcs_conf_clock_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bus.log") << text(conformLog(30, false));
  c::LogTraceOptions o;
  auto t = c::traceFromLogFile((dir / "bus.log").string(), o);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->clock, c::LogClock::Unknown);
  std::ofstream(dir / "metrics.json") << "{\n  \"scenario\": \"x\",\n  \"clock\": \"lockstep\",\n  \"completed\": true\n}\n";
  t = c::traceFromLogFile((dir / "bus.log").string(), o);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->clock, c::LogClock::Lockstep);
  EXPECT_NE(t->clockSource.find("metrics.json"), std::string::npos);
  o.clock = c::LogClock::Realtime;  // --clock wins
  t = c::traceFromLogFile((dir / "bus.log").string(), o);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->clock, c::LogClock::Realtime);
  std::ofstream(dir / "metrics.json") << "{\"clock\":\"realtime\"}";
  EXPECT_EQ(c::clockOfRunDirectory(dir.string()), c::LogClock::Realtime);
  fs::remove_all(dir);
}

TEST(ConformanceLog, JunitCountsSkipsAsSkipped) {
  const auto res = judge(conformLog(kCycles, false), c::Target::Fsw, c::LogClock::Lockstep);
  const auto s = c::summarize(res);
  EXPECT_GT(s.skipped, 20u);
  EXPECT_EQ(s.failed, 0u);
  const std::string xml = c::junitXml(c::Target::Fsw, "log bus.log", res, 0.1);
  EXPECT_NE(xml.find("skipped=\"" + std::to_string(s.skipped) + "\""), std::string::npos);
  EXPECT_EQ(static_cast<std::size_t>(std::count(xml.begin(), xml.end(), '\n')), res.size() + 6);
  EXPECT_NE(xml.find("<skipped message=\"not judged: needs a live target"), std::string::npos);
  EXPECT_NE(c::formatTable(c::Target::Fsw, "log bus.log", res).find("not judged (SKIP)"), std::string::npos);
}

}  // namespace
