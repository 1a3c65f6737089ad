// Per-frame cost of the transports (docs/performance.md, protocol transport section). The closed loop's
// lock-step target (>= 1000x real time at 10 Hz with ~6-10 frames per cycle) leaves ~10 us per frame.
#include <unistd.h>

#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "adcs/protocol/transport/candump_log.hpp"
#include "adcs/protocol/transport/mem_bus.hpp"
#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::protocol::transport {
namespace {

using namespace std::chrono_literals;

CanFrame sample() {
  CanFrame f;
  f.id = 0x181;
  f.dlc = 8;
  f.data = {1, 2, 3, 4, 5, 6, 7, 8};
  return f;
}

BusOptions quiet() {
  BusOptions o;
  o.log = [](LogLevel, std::string_view) {};
  return o;
}

// One frame a -> b: sendto + recvmsg on loopback, same thread.
void BM_UdpFrameOneWay(benchmark::State& state) {
  const auto port = static_cast<std::uint16_t>(40000 + (::getpid() % 1000) * 16 % 16000);
  auto a = UdpBus::open(port, quiet());
  auto b = UdpBus::open(port, quiet());
  if (!a || !b) {
    state.SkipWithError("cannot open the UDP bus");
    return;
  }
  (void)(*a)->receive(0ns);
  const CanFrame f = sample();
  for (auto _ : state) {
    (void)(*a)->send(f);
    auto r = (*b)->receive(100ms);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_UdpFrameOneWay);

// A lock-step control cycle's bus traffic: 8 frames plant -> fsw, 1 frame back.
void BM_UdpLockstepCycle(benchmark::State& state) {
  const auto port = static_cast<std::uint16_t>(40000 + (::getpid() % 1000) * 16 % 16000 + 16);
  auto plant = UdpBus::open(port, quiet());
  auto fsw = UdpBus::open(port, quiet());
  if (!plant || !fsw) {
    state.SkipWithError("cannot open the UDP bus");
    return;
  }
  (void)(*plant)->receive(0ns);
  const CanFrame f = sample();
  for (auto _ : state) {
    for (int i = 0; i < 8; ++i) (void)(*plant)->send(f);
    for (int i = 0; i < 8; ++i) benchmark::DoNotOptimize((*fsw)->receive(100ms));
    (void)(*fsw)->send(f);
    benchmark::DoNotOptimize((*plant)->receive(100ms));
  }
  state.SetItemsProcessed(state.iterations() * 9);
}
BENCHMARK(BM_UdpLockstepCycle);

// The same cycle with the plant's burst as one sendBatch (one sendmmsg) and recvmmsg on the reader.
void BM_UdpLockstepCycleBatched(benchmark::State& state) {
  const auto port = static_cast<std::uint16_t>(40000 + (::getpid() % 1000) * 16 % 16000 + 32);
  auto plant = UdpBus::open(port, quiet());
  auto fsw = UdpBus::open(port, quiet());
  if (!plant || !fsw) {
    state.SkipWithError("cannot open the UDP bus");
    return;
  }
  (void)(*plant)->receive(0ns);
  const CanFrame f = sample();
  const std::vector<CanFrame> burst(8, f);
  for (auto _ : state) {
    (void)(*plant)->sendBatch(burst);
    for (int i = 0; i < 8; ++i) benchmark::DoNotOptimize((*fsw)->receive(100ms));
    (void)(*fsw)->send(f);
    benchmark::DoNotOptimize((*plant)->receive(100ms));
  }
  state.SetItemsProcessed(state.iterations() * 9);
}
BENCHMARK(BM_UdpLockstepCycleBatched);

void BM_MemFrameOneWay(benchmark::State& state) {
  auto hub = MemBusHub::create();
  auto a = hub->attach("a"), b = hub->attach("b");
  const CanFrame f = sample();
  for (auto _ : state) {
    (void)a->send(f);
    benchmark::DoNotOptimize(b->receive(0ns));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MemFrameOneWay);

void BM_CandumpFormatParse(benchmark::State& state) {
  const LogRecord r{1'700'000'000'123'456'000, "vcan0", sample()};
  for (auto _ : state) {
    auto line = formatLogLine(r);
    benchmark::DoNotOptimize(parseLogLine(line));
  }
}
BENCHMARK(BM_CandumpFormatParse);

}  // namespace
}  // namespace adcs::protocol::transport

BENCHMARK_MAIN();
