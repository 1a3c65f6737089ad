// Unit tests of the fault-injecting bus decorator over the in-memory bus (issue 8 "Fault injection"):
// each fault kind does exactly what it says to exactly the frames it matches, counted and recorded with
// its time; seeded determinism; the parsers' errors name the bad key.
#include <gtest/gtest.h>

#include <bit>
#include <set>
#include <unistd.h>
#include <fstream>
#include <sstream>

#include "adcs/protocol/faults/faulty_bus.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"

namespace {
namespace f = adcs::protocol::faults;
namespace t = adcs::protocol::transport;
using adcs::protocol::CanFrame;

CanFrame frame(std::uint32_t id, std::uint8_t dlc = 8, std::uint8_t fill = 0xA5) {
  CanFrame c;
  c.id = id;
  c.dlc = dlc;
  for (std::size_t i = 0; i < 8; ++i) c.data[i] = static_cast<std::uint8_t>(fill + i);
  return c;
}
CanFrame sync(std::uint8_t counter) {
  CanFrame c;
  c.id = 0x080;
  c.dlc = 1;
  c.data[0] = counter;
  return c;
}

f::FaultRule rule(std::string_view spec) {
  auto r = f::parseFaultSpec(spec);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().message);
  return r ? *r : f::FaultRule{};
}

// Two nodes on one hub; `a` wrapped with the plan, `b` plain. The fake clock drives delays and babble.
struct Rig {
  std::shared_ptr<t::MemBusHub> hub = t::MemBusHub::create(1 << 16);
  std::int64_t clock = 0;
  std::unique_ptr<f::FaultyBus> a;
  std::unique_ptr<t::Bus> b;
  explicit Rig(f::FaultPlan plan) {
    f::FaultyBusOptions o;
    o.clock_ns = [this] { return clock; };
    a = std::make_unique<f::FaultyBus>(hub->attach("a"), std::move(plan), o);
    b = hub->attach("b");
  }
  static std::vector<CanFrame> drain(t::Bus& bus) {
    std::vector<CanFrame> v;
    for (;;) {
      auto r = bus.receive(std::chrono::nanoseconds(0));
      if (!r || !*r) break;
      v.push_back((*r)->frame);
    }
    return v;
  }
};

f::FaultPlan plan(std::initializer_list<std::string_view> specs, std::uint64_t seed = 1) {
  f::FaultPlan p;
  p.seed = seed;
  for (auto s : specs) p.rules.push_back(rule(s));
  return p;
}

TEST(ProtocolFaults, DropWithProbabilityOneRemovesOnlyTheMatchedIds) {
  Rig rig(plan({"drop:ids=0x191+0x291,direction=send"}));
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(rig.a->send(frame(0x191)));
    ASSERT_TRUE(rig.a->send(frame(0x291)));
    ASSERT_TRUE(rig.a->send(frame(0x391, 4)));
  }
  const auto got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 10u);
  for (const auto& g : got) EXPECT_EQ(g.id, 0x391u);
  EXPECT_EQ(rig.a->faultCounters().of(f::FaultKind::Drop), 20u);
  EXPECT_EQ(rig.a->events().size(), 20u);
  EXPECT_EQ(rig.a->events().front().frame.id, 0x191u);
}

TEST(ProtocolFaults, RandomDropRateIsSeededAndEveryLossIsCounted) {
  const auto run = [](std::uint64_t seed) {
    Rig rig(plan({"drop:probability=0.1"}, seed));
    std::vector<int> pattern;
    for (int k = 0; k < 10000; ++k) {
      (void)rig.a->send(frame(0x191, 8, static_cast<std::uint8_t>(k)));
      const auto got = Rig::drain(*rig.b);
      pattern.push_back(got.empty() ? 0 : 1);
    }
    return std::pair{pattern, rig.a->faultCounters().of(f::FaultKind::Drop)};
  };
  const auto [p1, d1] = run(7);
  const auto [p2, d2] = run(7);
  const auto [p3, d3] = run(8);
  EXPECT_EQ(p1, p2);  // same seed, same losses
  EXPECT_NE(p1, p3);  // another seed, other losses
  // Binomial(10000, 0.1): mean 1000, sigma 30; +-6 sigma.
  EXPECT_GT(d1, 820u);
  EXPECT_LT(d1, 1180u);
  std::uint64_t lost = 0;
  for (int x : p1) lost += x == 0 ? 1u : 0u;
  EXPECT_EQ(lost, d1);  // every missing frame is one counted drop
  (void)d2;
  (void)d3;
}

TEST(ProtocolFaults, BurstDropsConsecutiveFrames) {
  Rig rig(plan({"drop:probability=0.02,burst=4"}, 3));
  std::vector<int> seen;
  for (int k = 0; k < 5000; ++k) {
    (void)rig.a->send(frame(0x192));
    seen.push_back(Rig::drain(*rig.b).empty() ? 0 : 1);
  }
  // Every run of losses is a multiple of 4 long (bursts may chain), except one cut by the end.
  int run = 0, runs = 0;
  for (std::size_t i = 0; i <= seen.size(); ++i) {
    if (i < seen.size() && seen[i] == 0) {
      ++run;
    } else if (run > 0) {
      if (i < seen.size()) {
        EXPECT_EQ(run % 4, 0) << "run ending at " << i;
      }
      ++runs;
      run = 0;
    }
  }
  EXPECT_GT(runs, 40);  // ~5000*0.02/(1+0.06) triggers
}

TEST(ProtocolFaults, DelayHoldsTheFrameUntilTheClockPassesWithinJitter) {
  Rig rig(plan({"delay:ids=0x191,delay_s=0.02,jitter_s=0.005"}));
  ASSERT_TRUE(rig.a->send(frame(0x191)));
  ASSERT_TRUE(rig.a->send(frame(0x291)));  // not matched: passes at once, overtaking
  auto got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x291u);
  rig.clock = 14'999'999;  // before the earliest possible release (20 - 5 ms)
  rig.a->service();
  EXPECT_TRUE(Rig::drain(*rig.b).empty());
  rig.clock = 25'000'001;  // after the latest possible release
  rig.a->service();
  got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x191u);
  EXPECT_EQ(rig.a->faultCounters().of(f::FaultKind::Delay), 1u);
  EXPECT_NE(rig.a->events().at(0).detail.find("delay"), std::string::npos);
}

TEST(ProtocolFaults, ReceiveSideDelayIsReleasedByReceive) {
  Rig rig(plan({"delay:direction=receive,delay_s=0.01"}));
  ASSERT_TRUE(rig.b->send(frame(0x213)));
  auto r = rig.a->receive(std::chrono::nanoseconds(0));
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->has_value());
  rig.clock = 10'000'000;
  r = rig.a->receive(std::chrono::nanoseconds(0));
  ASSERT_TRUE(r && r->has_value());
  EXPECT_EQ((*r)->frame.id, 0x213u);
}

TEST(ProtocolFaults, DuplicateDeliversTwice) {
  Rig rig(plan({"duplicate:ids=0x080"}));
  ASSERT_TRUE(rig.a->send(sync(1)));
  ASSERT_TRUE(rig.a->send(frame(0x191)));
  const auto got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], sync(1));
  EXPECT_EQ(got[1], sync(1));
  EXPECT_EQ(got[2].id, 0x191u);
}

TEST(ProtocolFaults, ReorderSwapsWithTheNextFrame) {
  Rig rig(plan({"reorder:ids=0x191"}));
  ASSERT_TRUE(rig.a->send(frame(0x191)));
  ASSERT_TRUE(rig.a->send(frame(0x291)));
  ASSERT_TRUE(rig.a->send(frame(0x391, 4)));
  const auto got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].id, 0x291u);
  EXPECT_EQ(got[1].id, 0x191u);
  EXPECT_EQ(got[2].id, 0x391u);
}

TEST(ProtocolFaults, ReorderedFrameIsReleasedAfterOnePeriodWhenNothingFollows) {
  Rig rig(plan({"reorder:ids=0x191"}));
  ASSERT_TRUE(rig.a->send(frame(0x191)));
  EXPECT_TRUE(Rig::drain(*rig.b).empty());
  rig.clock = 100'000'000;
  rig.a->service();
  EXPECT_EQ(Rig::drain(*rig.b).size(), 1u);
}

TEST(ProtocolFaults, CorruptFlipsExactlyTheRequestedBits) {
  Rig rig(plan({"corrupt:bits=1"}, 11));
  for (int k = 0; k < 200; ++k) {
    const CanFrame sent = frame(0x191, 8, static_cast<std::uint8_t>(k));
    ASSERT_TRUE(rig.a->send(sent));
    const auto got = Rig::drain(*rig.b);
    ASSERT_EQ(got.size(), 1u);
    int flipped = 0;
    for (std::size_t i = 0; i < 8; ++i) flipped += std::popcount(static_cast<unsigned>(got[0].data[i] ^ sent.data[i]));
    EXPECT_EQ(flipped, 1);
    EXPECT_EQ(got[0].id, sent.id);
    EXPECT_EQ(got[0].dlc, sent.dlc);
  }
  // A 1-byte frame: the flip stays inside byte 0.
  ASSERT_TRUE(rig.a->send(sync(5)));
  const auto got = Rig::drain(*rig.b);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::popcount(static_cast<unsigned>(got[0].data[0] ^ 5u)), 1);
  EXPECT_EQ(got[0].data[1], 0u);
}

TEST(ProtocolFaults, WrongDlcFixedAndRandom) {
  {
    Rig rig(plan({"wrong_dlc:ids=0x191,dlc=3"}));
    ASSERT_TRUE(rig.a->send(frame(0x191)));
    const auto got = Rig::drain(*rig.b);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].dlc, 3u);
  }
  Rig rig(plan({"wrong_dlc"}, 5));
  std::set<int> dlcs;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(rig.a->send(frame(0x191)));
    const auto got = Rig::drain(*rig.b);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_NE(got[0].dlc, 8u);
    EXPECT_LE(got[0].dlc, 15u);
    dlcs.insert(got[0].dlc);
  }
  EXPECT_EQ(dlcs.size(), 15u);  // every other DLC 0..15 occurs
}

TEST(ProtocolFaults, SilentNodeInABusTimeWindowThenBack) {
  // Bus time from SYNC: SYNC n opens t = (n-1) * 0.1 s. The BMX160 (0x11) is silent for 1 <= t < 2 s.
  Rig rig(plan({"silent:node=bmx160,start_s=1,end_s=2"}));
  std::vector<int> magSeen;
  for (int n = 1; n <= 30; ++n) {
    ASSERT_TRUE(rig.a->send(sync(static_cast<std::uint8_t>(n))));
    ASSERT_TRUE(rig.a->send(frame(0x191)));  // BMX160
    ASSERT_TRUE(rig.a->send(frame(0x192)));  // SUN_EPS: never affected
    int mag = 0, sun = 0;
    for (const auto& g : Rig::drain(*rig.b)) {
      mag += g.id == 0x191 ? 1 : 0;
      sun += g.id == 0x192 ? 1 : 0;
    }
    EXPECT_EQ(sun, 1);
    magSeen.push_back(mag);
  }
  for (int n = 1; n <= 30; ++n) {
    const double tbus = (n - 1) * 0.1;
    EXPECT_EQ(magSeen[static_cast<std::size_t>(n - 1)], (tbus >= 1.0 - 1e-9 && tbus < 2.0 - 1e-9) ? 0 : 1) << "SYNC " << n;
  }
  EXPECT_EQ(rig.a->faultCounters().of(f::FaultKind::Silent), 10u);
  EXPECT_NEAR(rig.a->events().front().busTime_s, 1.0, 1e-9);
  EXPECT_NEAR(rig.a->events().back().busTime_s, 1.9, 1e-9);
}

TEST(ProtocolFaults, ErrorFrameInjectedBeforeTheMatchedFrame) {
  Rig rig(plan({"error_frame:direction=receive,ids=0x213"}));
  ASSERT_TRUE(rig.b->send(frame(0x213)));
  ASSERT_TRUE(rig.b->send(frame(0x190)));
  std::vector<CanFrame> got = Rig::drain(*rig.a);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(got[0].error);
  EXPECT_EQ(got[1].id, 0x213u);
  EXPECT_EQ(got[2].id, 0x190u);
  EXPECT_EQ(rig.a->faultCounters().of(f::FaultKind::ErrorFrame), 1u);
}

TEST(ProtocolFaults, BabblerFloodsAtItsRateAndStops) {
  f::FaultPlan p = plan({"babble:babble_id=0x7F0,rate_hz=1000,start_s=0,end_s=0.5"});
  p.timeBase = f::TimeBase::Clock;
  Rig rig(std::move(p));
  std::size_t flood = 0;
  for (int ms = 0; ms <= 1000; ms += 10) {
    rig.clock = static_cast<std::int64_t>(ms) * 1'000'000;
    rig.a->service();
    for (const auto& g : Rig::drain(*rig.b)) flood += g.id == 0x7F0 ? 1u : 0u;
  }
  // 0 <= t < 0.5 s at 1000/s, polled every 10 ms: one at onset, then up to floor(0.49*1000)+1 = 491.
  EXPECT_EQ(flood, 491u);
  EXPECT_EQ(rig.a->faultCounters().of(f::FaultKind::Babble), 491u);
  ASSERT_EQ(rig.a->events().size(), 2u);
  EXPECT_EQ(rig.a->events()[0].detail, "babble start");
  EXPECT_NE(rig.a->events()[1].detail.find("491"), std::string::npos);
}

TEST(ProtocolFaults, ReceiveSideBabbleIsBounded) {
  f::FaultPlan p = plan({"babble:direction=receive,rate_hz=100000"});
  p.timeBase = f::TimeBase::Clock;
  f::FaultyBusOptions o;
  std::int64_t clock = 0;
  o.clock_ns = [&] { return clock; };
  o.maxBabblePerCall = 256;
  auto hub = t::MemBusHub::create();
  f::FaultyBus bus(hub->attach("a"), std::move(p), o);
  for (int k = 0; k < 100; ++k) {
    clock += 10'000'000;  // 1000 flood frames due per step, never read
    bus.service();
  }
  auto r = bus.receive(std::chrono::nanoseconds(0));
  ASSERT_TRUE(r && r->has_value());
  EXPECT_EQ((*r)->frame.id, 0x7F0u);
  EXPECT_GT(bus.faultCounters().babbleOverflow, 0u);
  std::size_t n = 1;
  while (true) {
    auto x = bus.receive(std::chrono::nanoseconds(0));
    if (!x || !*x) break;
    if (++n > 10000) break;
  }
  EXPECT_LE(n, 256u + 256u);  // the queue never held more than its bound (plus one refill)
}

TEST(ProtocolFaults, EventLogCsvAndJson) {
  Rig rig(plan({"drop:ids=0x191", "duplicate:ids=0x291"}));
  ASSERT_TRUE(rig.a->send(sync(1)));
  ASSERT_TRUE(rig.a->send(frame(0x191)));
  ASSERT_TRUE(rig.a->send(frame(0x291)));
  const auto dir = std::filesystem::temp_directory_path() / ("faults-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(rig.a->writeEventLog(dir / "faults.csv"));
  ASSERT_TRUE(rig.a->writeEventLog(dir / "faults.jsonl"));
  std::ifstream csv(dir / "faults.csv");
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(csv, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "t_clock_s,t_bus_s,kind,direction,rule,id,dlc,data,detail");
  EXPECT_EQ(lines[1], "0.000000000,0.000,drop,send,0,0x191,8,A5A6A7A8A9AAABAC,drop");
  EXPECT_EQ(lines[2], "0.000000000,0.000,duplicate,send,1,0x291,8,A5A6A7A8A9AAABAC,duplicate");
  std::ifstream js(dir / "faults.jsonl");
  std::getline(js, line);
  EXPECT_EQ(line, "{\"t_clock_s\":0.000000000,\"t_bus_s\":0.000,\"kind\":\"drop\",\"direction\":\"send\",\"rule\":0,"
                  "\"id\":\"0x191\",\"error\":false,\"dlc\":8,\"data\":\"A5A6A7A8A9AAABAC\",\"detail\":\"drop\"}");
  std::filesystem::remove_all(dir);
}

// The event log is streamed: a process killed mid-run (nothing destroyed, as under SIGKILL) leaves
// every event recorded up to the last flush on disk; the destructor adds the trailer. Flush period 0
// here, so every event is on disk at once.
TEST(ProtocolFaults, EventLogIsStreamedWhileTheBusIsAlive) {
  const auto dir = std::filesystem::temp_directory_path() / ("faults-stream-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "faults-fsw.csv";
  const auto readLines = [&] {
    std::ifstream in(path);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  {
    auto hub = t::MemBusHub::create(1 << 16);
    f::FaultyBusOptions o;
    std::int64_t clock = 0;
    o.clock_ns = [&] { return clock; };
    o.eventLog = path;
    o.eventLogFlushPeriod_ns = 0;
    o.maxEvents = 2;
    f::FaultyBus bus(hub->attach("a"), plan({"drop:ids=0x191"}), o);
    ASSERT_EQ(readLines(), (std::vector<std::string>{"t_clock_s,t_bus_s,kind,direction,rule,id,dlc,data,detail"}));
    ASSERT_TRUE(bus.send(sync(1)));
    ASSERT_TRUE(bus.send(frame(0x191)));
    auto lines = readLines();
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1], "0.000000000,0.000,drop,send,0,0x191,8,A5A6A7A8A9AAABAC,drop");
    clock = 100'000'000;
    ASSERT_TRUE(bus.send(frame(0x191)));
    ASSERT_TRUE(bus.send(frame(0x191)));  // beyond maxEvents: counted, not recorded
    lines = readLines();
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[2].rfind("0.100000000,", 0), 0u) << lines[2];
  }
  const auto lines = readLines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[3], "# 1 further events counted but not recorded");
  std::filesystem::remove_all(dir);
}

TEST(ProtocolFaults, EmptyPlanLeavesTheBusUnwrapped) {
  auto hub = t::MemBusHub::create();
  auto bus = hub->attach("x");
  t::Bus* raw = bus.get();
  auto out = f::wrapWithFaults(std::move(bus), f::FaultPlan{});
  EXPECT_EQ(out.get(), raw);
  auto wrapped = f::applyFaults(std::move(out), nullptr, {"drop:probability=0.5"});
  ASSERT_TRUE(wrapped);
  EXPECT_NE(wrapped->get(), raw);
  EXPECT_NE((*wrapped)->uri().find("faults("), std::string::npos);
}

// ------------------------------------------------------------------ parsers

TEST(ProtocolFaultsParse, TomlPlan) {
  const auto root = toml::parse(R"(
[bus_faults]
seed = 42
time_base = "sync"
period_s = 0.1
[[bus_faults.rule]]
kind = "drop"
direction = "receive"
ids = [0x191, "0x291"]
probability = 0.1
burst = 2
[[bus_faults.rule]]
kind = "silent"
node = "bmx160"
start_s = 10.0
end_s = 70.0
[[bus_faults.rule]]
kind = "babble"
babble_id = 0x7F0
rate_hz = 8000
)");
  auto p = f::parseFaultPlanToml(*root["bus_faults"].as_table());
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->seed, 42u);
  ASSERT_EQ(p->rules.size(), 3u);
  EXPECT_EQ(p->rules[0].kind, f::FaultKind::Drop);
  EXPECT_EQ(p->rules[0].direction, f::Direction::Receive);
  EXPECT_EQ(p->rules[0].match.ids, (std::vector<std::uint32_t>{0x191, 0x291}));
  EXPECT_DOUBLE_EQ(p->rules[0].probability, 0.1);
  EXPECT_EQ(p->rules[0].burst, 2);
  EXPECT_EQ(p->rules[1].match.node, 0x11u);
  EXPECT_DOUBLE_EQ(p->rules[1].end_s, 70.0);
  EXPECT_EQ(p->rules[2].babbleId, 0x7F0u);
}

struct BadCase {
  const char* toml;
  const char* message;
};

TEST(ProtocolFaultsParse, TomlErrorsNameTheBadKey) {
  const BadCase cases[] = {
      {"[bus_faults]\nsed = 1\n", "bus_faults: sed: unknown key (seed, time_base, period_s, rule)"},
      {"[[bus_faults.rule]]\nkind = \"drop\"\nprobabilty = 0.1\n", "bus_faults.rule[0]: probabilty: unknown key"},
      {"[[bus_faults.rule]]\nkind = \"loose\"\n",
       "bus_faults.rule[0]: kind: unknown fault kind 'loose' (drop, delay, duplicate, reorder, corrupt, wrong_dlc, babble, silent, error_frame)"},
      {"[[bus_faults.rule]]\nprobability = 0.1\n", "bus_faults.rule[0]: kind: required"},
      {"[[bus_faults.rule]]\nkind = \"drop\"\n[[bus_faults.rule]]\nkind = \"drop\"\nprobability = 1.5\n",
       "bus_faults.rule[1]: probability: must be in 0..1"},
      {"[[bus_faults.rule]]\nkind = \"drop\"\nids = [0x191, \"x\"]\n", "bus_faults.rule[0]: ids: 'x' is not a CAN identifier"},
      {"[[bus_faults.rule]]\nkind = \"silent\"\nnode = \"star_tracker\"\n",
       "bus_faults.rule[0]: node: must be obc, adcs, bmx160, sun_eps, mtq, gnss or a node ID 1..0x3F"},
      {"[[bus_faults.rule]]\nkind = \"drop\"\nstart_s = 5.0\nend_s = 4.0\n", "bus_faults.rule[0]: end_s: must be greater than start_s"},
      {"[[bus_faults.rule]]\nkind = \"babble\"\nids = [0x191]\n",
       "bus_faults.rule[0]: ids: a babble rule injects frames and matches none: use babble_id"},
      {"[[bus_faults.rule]]\nkind = \"delay\"\n", "bus_faults.rule[0]: delay_s: a delay rule needs delay_s or jitter_s > 0"},
      {"[[bus_faults.rule]]\nkind = \"error_frame\"\ndirection = \"send\"\n",
       "bus_faults.rule[0]: direction: error frames are injected on receive (a node cannot send one)"},
      {"[[bus_faults.rule]]\nkind = \"wrong_dlc\"\ndlc = 16\n", "bus_faults.rule[0]: dlc: must be in 0..15"},
      {"[bus_faults]\ntime_base = \"wall\"\n", "bus_faults: time_base: must be \"sync\" or \"clock\""},
  };
  for (const auto& c : cases) {
    const auto root = toml::parse(c.toml);
    auto p = f::parseFaultPlanToml(*root["bus_faults"].as_table());
    ASSERT_FALSE(p) << c.toml;
    EXPECT_EQ(p.error().message, c.message);
  }
}

TEST(ProtocolFaultsParse, CommandLineSpecs) {
  f::FaultPlan p;
  auto r = f::applyFaultSpecs(p, {"seed=9", "time_base=clock", "drop:probability=0.1,ids=0x191+0x291,direction=receive",
                                  "silent:node=0x11,start_s=10,end_s=70", "delay:delay_s=0.02,jitter_s=0.01"});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(p.seed, 9u);
  EXPECT_EQ(p.timeBase, f::TimeBase::Clock);
  ASSERT_EQ(p.rules.size(), 3u);
  EXPECT_EQ(p.rules[0].match.ids, (std::vector<std::uint32_t>{0x191, 0x291}));
  EXPECT_EQ(p.rules[1].match.node, 0x11u);
  EXPECT_DOUBLE_EQ(p.rules[2].jitter_s, 0.01);

  const std::pair<const char*, const char*> bad[] = {
      {"drop:probabilty=0.1", "--fault 'drop:probabilty=0.1': probabilty: unknown key"},
      {"drop:probability", "--fault 'drop:probability': probability: expected key=value"},
      {"drop:probability=abc", "--fault 'drop:probability=abc': probability: must be a number, got 'abc'"},
      {"drop:burst=2,burst=3", "--fault 'drop:burst=2,burst=3': burst: given twice"},
      {"lose:probability=0.1",
       "--fault 'lose:probability=0.1': kind: unknown fault kind 'lose' (drop, delay, duplicate, reorder, corrupt, wrong_dlc, babble, silent, error_frame)"},
      {"seed=-1", "--fault 'seed=-1': seed: must be a non-negative integer"},
  };
  for (const auto& [spec, message] : bad) {
    f::FaultPlan q;
    auto e = f::applyFaultSpecs(q, {spec});
    ASSERT_FALSE(e) << spec;
    EXPECT_EQ(e.error().message, message);
  }
}

TEST(ProtocolFaultsParse, NodeMatchUsesTheLowSixBits) {
  f::FrameMatch m;
  m.node = 0x10;  // ADCS
  EXPECT_TRUE(m.matches(frame(0x190)));
  EXPECT_TRUE(m.matches(frame(0x1D0)));   // TPDO5 at +0x40 (ICD "Nodes")
  EXPECT_TRUE(m.matches(frame(0x710, 1)));
  EXPECT_FALSE(m.matches(frame(0x191)));
  EXPECT_FALSE(m.matches(sync(1)));
}

}  // namespace
