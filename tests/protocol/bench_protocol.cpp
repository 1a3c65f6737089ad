// bench_protocol: encode/decode cost of the ICD codec and one SDO TLE upload through the server.
// Numbers go in docs/performance.md "protocol".
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo_client.hpp"
#include "adcs/protocol/sdo_server.hpp"

namespace {

using namespace adcs::protocol;

void BM_EncodeMagnetometer(benchmark::State& s) {
  MagnetometerSample m{{21.3e-6, -4.2e-6, 38.7e-6}, {true, false, false, false}, 17};
  for (auto _ : s) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(encode(m));
  }
}
BENCHMARK(BM_EncodeMagnetometer);

void BM_DecodeMagnetometer(benchmark::State& s) {
  const CanFrame f = encode(MagnetometerSample{{21.3e-6, -4.2e-6, 38.7e-6}, {true, false, false, false}, 17});
  for (auto _ : s) {
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(decode(f));
  }
}
BENCHMARK(BM_DecodeMagnetometer);

void BM_DecodeGyro(benchmark::State& s) {
  const CanFrame f = encode(GyroSample{{0.01, -0.02, 0.5}, GyroRange::Dps250, {true, false, false, false}, 17});
  for (auto _ : s) {
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(decode(f));
  }
}
BENCHMARK(BM_DecodeGyro);

// One control cycle as the flight software sees it: SYNC + 6 sensor frames decoded, MTQ command and
// 4 telemetry frames encoded.
void BM_ControlCycleCodec(benchmark::State& s) {
  std::vector<CanFrame> in = {encode(Sync{17}),
                              encode(MagnetometerSample{{21.3e-6, -4.2e-6, 38.7e-6}, {true, false, false, false}, 17}),
                              encode(GyroSample{{0.01, -0.02, 0.5}, GyroRange::Dps250, {true, false, false, false}, 17}),
                              encode(ImuTemperature{297.0, {true, false, false, false}, 17})};
  SunSensorSample sun;
  sun.syncCounter = 17;
  for (auto& c : sun.current) c = 100e-6;
  for (const auto& f : encodeSunSensor(sun)) in.push_back(f);
  for (auto _ : s) {
    int ok = 0;
    for (const auto& f : in) ok += decode(f).has_value() ? 1 : 0;
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(encode(MtqCommand{{0.4, -0.1, 0.0}, {true, true, false}, 17}));
    benchmark::DoNotOptimize(encode(AdcsAttitudeEstimate{{0.92, 0.0, 0.38, 0.0}}));
    benchmark::DoNotOptimize(encode(AdcsRateEstimate{{1e-3, 0, 0}, AdcsMode::Nominal, false, true, true, 17}));
    benchmark::DoNotOptimize(encode(AdcsGyroBias{{1e-4, 0, 0}, {}, 17}));
    benchmark::DoNotOptimize(encode(AdcsAttitudeError{{1e-3, 0, 0}, true, false, 17}));
  }
  s.SetItemsProcessed(static_cast<std::int64_t>(s.iterations()) * 16);
}
BENCHMARK(BM_ControlCycleCodec);

void BM_ParseCandumpLine(benchmark::State& s) {
  const std::string line = "(1700000000.123456) vcan0 191#6400CEFF97000107";
  for (auto _ : s) benchmark::DoNotOptimize(parseFrameText(line));
}
BENCHMARK(BM_ParseCandumpLine);

class NullStore : public OdHandler {
 public:
  tl::expected<std::size_t, SdoAbortCode> read(const OdEntry& e, std::span<std::uint8_t> out) override {
    const std::size_t n = odTypeSize(e.type);
    std::fill_n(out.begin(), n, std::uint8_t{0});
    return n;
  }
  tl::expected<void, SdoAbortCode> write(const OdEntry&, std::span<const std::uint8_t>) override { return {}; }
};

// A full 140-byte TLE download (initiate + 20 segments, validation included) client <-> server.
void BM_SdoTleDownload(benchmark::State& s) {
  const std::string tle =
      "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927\n"
      "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537\n";
  NullStore store;
  SdoServer server(NodeId::Adcs, adcsObjectDictionary(), store);
  SdoClient client(NodeId::Adcs);
  const std::span bytes(reinterpret_cast<const std::uint8_t*>(tle.data()), tle.size());
  std::int64_t now = 0;
  for (auto _ : s) {
    std::optional<CanFrame> req = *client.startDownload(od::kTleUpload, bytes, now);
    while (req) {
      auto resp = server.onFrame(*req, now);
      auto step = client.onFrame(*resp, now);
      req = step.toSend;
    }
    if (client.state() != SdoTransferState::Completed) s.SkipWithError("transfer failed");
    ++now;
  }
}
BENCHMARK(BM_SdoTleDownload);

}  // namespace

BENCHMARK_MAIN();
