// replay: a recording played to a (fake, deterministic) flight software on the in-memory bus; identical
// answers pass, a changed or missing answer is found at its cycle.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/tools/replay.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"

namespace t = adcs::bench::tools;
namespace p = adcs::protocol;
namespace tr = adcs::protocol::transport;

namespace {
// The fake flight software: answers SYNC k + magnetometer with a rate frame and a magnetorquer command
// derived from the field (a B-dot-like sign law), and a heartbeat every 10th cycle.
std::vector<p::CanFrame> answers(std::size_t cycle, const p::MagnetometerSample& m, double dutyOffset) {
  p::AdcsRateEstimate rate;
  rate.omega_BI_B_radps = {m.magField_S_T[0] * 100.0, 0.0, 0.0};
  rate.mode = p::AdcsMode::Detumbling;
  rate.syncCounter = m.syncCounter;
  p::MtqCommand cmd;
  for (std::size_t i = 0; i < 3; ++i) cmd.duty[i] = std::clamp(m.magField_S_T[i] * 2e4 + dutyOffset, -1.0, 1.0);
  cmd.enabled = {true, true, true};
  cmd.syncCounter = m.syncCounter;
  std::vector<p::CanFrame> out{p::encode(rate), p::encode(cmd)};
  if (cycle % 10 == 0) out.push_back(p::encode(p::Heartbeat{p::NodeId::Adcs, p::NmtState::Operational}));
  return out;
}

p::MagnetometerSample field(std::size_t cycle, std::uint8_t counter) {
  p::MagnetometerSample m;
  const double x = static_cast<double>(cycle);
  m.magField_S_T = {20e-6 * std::sin(0.1 * x), -15e-6 * std::cos(0.07 * x), 30e-6};
  m.status.valid = true;
  m.syncCounter = counter;
  return m;
}

std::filesystem::path writeRecording(std::size_t cycles, bool withSdo = false) {
  const auto path = std::filesystem::temp_directory_path() / fmt::format("adcs_replay_{}.log", ::getpid());
  std::ofstream f(path);
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  f << p::formatCandumpLine(p::encode(p::NmtCommand{p::NmtCommandSpecifier::Start, 0}), t0, "vcan0") << "\n";
  for (std::size_t k = 0; k < cycles; ++k) {
    const auto counter = static_cast<std::uint8_t>(k % 240 + 1);
    const std::int64_t ts = t0 + 10'000'000 + static_cast<std::int64_t>(k) * 100'000'000;
    f << p::formatCandumpLine(p::encode(p::Sync{counter}), ts, "vcan0") << "\n";
    const auto m = field(k, counter);
    f << p::formatCandumpLine(p::encode(m), ts + 1'000'000, "vcan0") << "\n";
    // The flight software sees the field as the wire carries it (0.3 uT steps).
    const auto onWire = std::get<p::MagnetometerSample>(*p::decode(p::encode(m)));
    std::int64_t dt = 2'000'000;
    for (const auto& a : answers(k, onWire, 0.0)) f << p::formatCandumpLine(a, ts + (dt += 100'000), "vcan0") << "\n";
    // An SDO request in cycle 5 whose response the recorder logged in cycle 6 (after the next SYNC).
    if (withSdo && k == 5) f << p::formatCandumpLine(p::encode(p::SdoRequest{p::NodeId::Adcs, {0x40, 0x00, 0x10, 0, 0, 0, 0, 0}}), ts + 5'000'000, "vcan0") << "\n";
    if (withSdo && k == 6) f << p::formatCandumpLine(p::encode(p::SdoResponse{p::NodeId::Adcs, {0x4F, 0x00, 0x10, 0, 7, 0, 0, 0}}), ts + 50'000, "vcan0") << "\n";
  }
  return path;
}

struct FakeFsw {
  std::unique_ptr<tr::Bus> bus;
  std::atomic<bool> stop{false};
  std::thread th;
  FakeFsw(std::shared_ptr<tr::MemBusHub> hub, std::size_t badCycle, std::size_t silentFrom) : bus(hub->attach("fsw")) {
    th = std::thread([this, badCycle, silentFrom] {
      std::int64_t cycle = -1;
      while (!stop) {
        auto f = bus->receive(std::chrono::milliseconds(20));
        if (!f || !*f) continue;
        auto msg = p::decode((*f)->frame);
        if (!msg) continue;
        if (std::holds_alternative<p::Sync>(*msg)) ++cycle;
        if (std::holds_alternative<p::SdoRequest>(*msg)) {
          (void)bus->send(p::encode(p::SdoResponse{p::NodeId::Adcs, {0x4F, 0x00, 0x10, 0, 7, 0, 0, 0}}));
        }
        if (const auto* m = std::get_if<p::MagnetometerSample>(&*msg)) {
          const auto k = static_cast<std::size_t>(cycle);
          if (k >= silentFrom) continue;
          for (const auto& a : answers(k, *m, k == badCycle ? 0.01 : 0.0)) (void)bus->send(a);
        }
      }
    });
  }
  ~FakeFsw() {
    stop = true;
    th.join();
  }
};
constexpr std::size_t kNever = 1u << 30;
}  // namespace

TEST(BenchReplay, ScriptSplitsPlantAndAdcsFrames) {
  const auto path = writeRecording(20);
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s) << s.error();
  ASSERT_EQ(s->preamble.size(), 1u);  // NMT start
  ASSERT_EQ(s->cycles.size(), 20u);
  for (const auto& c : s->cycles) {
    ASSERT_EQ(c.played.size(), 2u);  // SYNC + magnetometer
    EXPECT_EQ(c.played[0].frame.id, p::cob::kSync);
    ASSERT_EQ(c.expected.size(), 2u);  // 0x290 + 0x213 (heartbeat ignored)
  }
  EXPECT_TRUE(t::isAdcsFrame(p::encode(p::Heartbeat{p::NodeId::Adcs, p::NmtState::Operational})));
  EXPECT_FALSE(t::isAdcsFrame(p::encode(p::Heartbeat{p::NodeId::Mtq, p::NmtState::Operational})));
  EXPECT_TRUE(t::isAdcsFrame(p::encode(p::MtqCommand{})));
  EXPECT_FALSE(t::isAdcsFrame(p::encode(p::MtqStatus{})));
  EXPECT_FALSE(t::isAdcsFrame(p::encode(p::SdoRequest{})));   // 0x610: OBC -> ADCS
  EXPECT_TRUE(t::isAdcsFrame(p::encode(p::SdoResponse{})));   // 0x590: ADCS -> OBC
  EXPECT_TRUE(t::isAdcsFrame(p::encode(p::AdcsFaultCounters{})));  // 0x1D0 (TPDO5)
  EXPECT_TRUE(t::isAdcsFrame(p::encode(p::Emergency{})));     // 0x090
  EXPECT_FALSE(t::isAdcsFrame(p::encode(p::Sync{})));
  std::filesystem::remove(path);
}

TEST(BenchReplay, IdenticalAnswersPass) {
  const auto path = writeRecording(100);
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s);
  auto hub = tr::MemBusHub::create();
  FakeFsw fsw(hub, kNever, kNever);
  auto bench = hub->attach("bench");
  const auto r = t::runReplay(*s, *bench, {});
  EXPECT_TRUE(r.ok()) << t::formatReplay(r);
  EXPECT_EQ(r.cycles, 100u);
  EXPECT_EQ(r.expectedFrames, 200u);
  EXPECT_EQ(r.receivedFrames, 200u);
  EXPECT_EQ(r.timeouts, 0u);
  std::filesystem::remove(path);
}

TEST(BenchReplay, AChangedAnswerIsFoundAtItsCycle) {
  const auto path = writeRecording(60);
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s);
  auto hub = tr::MemBusHub::create();
  FakeFsw fsw(hub, 30, kNever);
  auto bench = hub->attach("bench");
  const auto r = t::runReplay(*s, *bench, {});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.matchingCycles, 59u);
  ASSERT_EQ(r.mismatches.size(), 1u);
  EXPECT_EQ(r.mismatches[0].cycle, 30u);
  EXPECT_EQ(r.mismatchesById.at(p::cob::kMtqCommand), 1u);
  EXPECT_NE(r.mismatches[0].what.find("expected 213#"), std::string::npos) << r.mismatches[0].what;
  std::fputs(t::formatReplay(r).c_str(), stdout);  // the example in docs/bench.md
  std::filesystem::remove(path);
}

TEST(BenchReplay, MissingAnswersAreTimeoutsAndMismatches) {
  const auto path = writeRecording(50);
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s);
  auto hub = tr::MemBusHub::create();
  FakeFsw fsw(hub, kNever, 45);
  auto bench = hub->attach("bench");
  t::ReplayOptions o;
  o.timeout = std::chrono::milliseconds(300);  // generous: the fake answers within microseconds unless the machine is loaded
  const auto r = t::runReplay(*s, *bench, o);
  EXPECT_EQ(r.matchingCycles, 45u);
  EXPECT_EQ(r.timeouts, 5u);
  EXPECT_EQ(r.mismatchesById.at(p::cob::kMtqCommand), 5u);
  EXPECT_NE(r.mismatches[0].what.find("missing"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(BenchReplay, AnSdoResponseLoggedInTheNextCycleStillMatches) {
  // The fake answers the request within its own cycle; the recording has it one cycle later: compared as
  // the SDO sequence, not per cycle, this is a match.
  const auto path = writeRecording(20, true);
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s);
  ASSERT_EQ(s->asyncExpected.size(), 1u);
  auto hub = tr::MemBusHub::create();
  FakeFsw fsw(hub, kNever, kNever);
  auto bench = hub->attach("bench");
  const auto r = t::runReplay(*s, *bench, {});
  EXPECT_TRUE(r.ok()) << t::formatReplay(r);
  EXPECT_EQ(r.expectedFrames, 41u);
  std::filesystem::remove(path);
}

TEST(BenchReplay, LogPacingKeepsTheRecordedTiming) {
  const auto path = writeRecording(10);  // 10 cycles of 100 ms
  auto s = t::loadReplayScript(path.string(), {0x710});
  ASSERT_TRUE(s);
  auto hub = tr::MemBusHub::create();
  FakeFsw fsw(hub, kNever, kNever);
  auto bench = hub->attach("bench");
  t::ReplayOptions o;
  o.pacing = t::ReplayPacing::Log;
  o.timeout = std::chrono::milliseconds(100);
  const auto r = t::runReplay(*s, *bench, o);
  EXPECT_TRUE(r.ok()) << t::formatReplay(r);
  EXPECT_GT(r.wall_s, 0.95);  // the last SYNC at 910 ms after the first frame, plus 100 ms of collection
  std::filesystem::remove(path);
}

TEST(BenchReplay, CommandLineHelpAndBadInput) {
  const std::string exe = ADCS_BENCH_TOOLS_EXE;
  EXPECT_EQ(std::system((exe + " replay --help | grep -q Examples").c_str()), 0);
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " replay /nonexistent.log --bus udp:47990 2>/dev/null").c_str())), 2);
  const auto empty = std::filesystem::temp_directory_path() / fmt::format("adcs_replay_empty_{}.log", ::getpid());
  std::ofstream(empty) << "(1700000000.000000) vcan0 191#0000000000000001\n";
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " replay " + empty.string() + " --bus udp:47990 2>/dev/null").c_str())), 2);
  std::filesystem::remove(empty);
}
