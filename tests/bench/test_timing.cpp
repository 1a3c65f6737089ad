// timing: known lateness, latency, burst and counter faults on a synthetic timestamped stream.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/tools/timing.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/frame_text.hpp"

namespace t = adcs::bench::tools;
namespace p = adcs::protocol;
using RF = adcs::protocol::transport::ReceivedFrame;

namespace {
constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;
constexpr std::int64_t kPeriod = 100'000'000;

// Cycle k: SYNC at kT0 + k T + lateness(k); magnetometer +300 us, gyro +600 us; 0x213 at SYNC + latency(k).
std::vector<RF> stream(int n, const std::function<std::int64_t(int)>& lateness_ns,
                       const std::function<std::int64_t(int)>& latency_ns) {
  std::vector<RF> v;
  for (int k = 0; k < n; ++k) {
    const auto c = static_cast<std::uint8_t>(k % 240 + 1);
    const std::int64_t s = kT0 + k * kPeriod + lateness_ns(k);
    v.push_back({p::encode(p::Sync{c}), s});
    p::MagnetometerSample m;
    m.syncCounter = c;
    v.push_back({p::encode(m), s + 300'000});
    p::GyroSample g;
    g.syncCounter = c;
    v.push_back({p::encode(g), s + 600'000});
    const std::int64_t lat = latency_ns(k);
    if (lat >= 0) {
      p::MtqCommand cmd;
      cmd.syncCounter = c;
      v.push_back({p::encode(cmd), s + lat});
    }
  }
  return v;
}
}  // namespace

TEST(BenchTiming, LatenessLatencyAndBurstOfAKnownStream) {
  // Lateness (k mod 5) * 10 us -> 0..40 us, p50 20 us; latency 3.2 ms + (k mod 3) * 100 us.
  const auto v = stream(1000, [](int k) { return (k % 5) * 10'000; }, [](int k) { return 3'200'000 + (k % 3) * 100'000; });
  const auto r = t::analyseTiming(v, {});
  EXPECT_EQ(r.syncs, 1000u);
  EXPECT_EQ(r.syncMissing, 0u);
  EXPECT_EQ(r.responses, 1000u);
  EXPECT_EQ(r.responseMissing, 0u);
  EXPECT_EQ(r.responseLate, 0u);
  EXPECT_NEAR(r.syncLateness.min_us, 0.0, 1e-9);
  EXPECT_NEAR(r.syncLateness.max_us, 40.0, 1e-9);
  EXPECT_NEAR(r.syncLateness.p50_us, 20.0, 1e-9);
  EXPECT_EQ(r.syncLateness.histogram_1us.size(), 5u);
  EXPECT_EQ(r.syncLateness.histogram_1us.at(30), 200u);
  EXPECT_NEAR(r.syncPeriodError.min_us, -40.0, 1e-9);  // from lateness 40 back to 0
  EXPECT_NEAR(r.syncPeriodError.max_us, 10.0, 1e-9);
  EXPECT_NEAR(r.responseLatency.min_us, 3200.0, 1e-9);
  EXPECT_NEAR(r.responseLatency.max_us, 3400.0, 1e-9);
  EXPECT_NEAR(r.responseLatency.p50_us, 3300.0, 1e-9);
  EXPECT_NEAR(r.sensorBurst.min_us, 600.0, 1e-9);
  EXPECT_NEAR(r.sensorBurst.max_us, 600.0, 1e-9);
  ASSERT_TRUE(r.jitterById.count(p::cob::kSync));
  // SYNC intervals: 100.010 ms four times in five, then 99.960 ms; median 100.010 -> jitter 0 and -50 us.
  EXPECT_NEAR(r.jitterById.at(p::cob::kSync).max_us, 0.0, 1e-6);
  EXPECT_NEAR(r.jitterById.at(p::cob::kSync).min_us, -50.0, 1e-6);
}

TEST(BenchTiming, LatenessIsAgainstTheAbsoluteScheduleNotThePreviousSync) {
  // One SYNC 5 ms late, the rest on time: lateness max 5000 us with only one sample above 0, while the
  // period errors are +5000 and -5000 us (a relative-sleep schedule would drift instead).
  const auto v = stream(100, [](int k) { return k == 50 ? 5'000'000 : 0; }, [](int) { return 1'000'000; });
  const auto r = t::analyseTiming(v, {});
  EXPECT_NEAR(r.syncLateness.max_us, 5000.0, 1e-9);
  EXPECT_NEAR(r.syncLateness.p50_us, 0.0, 1e-9);
  EXPECT_NEAR(r.syncPeriodError.max_us, 5000.0, 1e-9);
  EXPECT_NEAR(r.syncPeriodError.min_us, -5000.0, 1e-9);
}

TEST(BenchTiming, MissesMissingAndOutOfOrderAreCounted) {
  auto v = stream(300, [](int) { return 0; }, [](int k) { return k == 10 ? -1 : (k == 20 ? 60'000'000 : 2'000'000); });
  // Drop SYNC 100 (a skipped counter), append a stale SYNC (counter of cycle 5) and a repeated one.
  v.erase(std::remove_if(v.begin(), v.end(), [](const RF& f) { return f.frame.id == 0x080 && f.timestamp_ns == kT0 + 100 * kPeriod; }), v.end());
  v.push_back({p::encode(p::Sync{6}), kT0 + 300 * kPeriod});
  v.push_back({p::encode(p::Sync{static_cast<std::uint8_t>(299 % 240 + 1)}), kT0 + 300 * kPeriod + 1000});
  const auto r = t::analyseTiming(v, {});
  EXPECT_EQ(r.syncMissing, 1u);
  EXPECT_EQ(r.syncOutOfOrder, 1u);
  EXPECT_EQ(r.syncRepeated, 1u);
  EXPECT_EQ(r.responseMissing, 1u);  // cycle 10
  EXPECT_EQ(r.responseLate, 1u);     // cycle 20: 60 ms > 50 ms
  EXPECT_EQ(r.responseStale, 1u);    // cycle 100's command arrives while cycle 99 is open
  // The lateness of the cycles after the skipped SYNC stays 0: k advanced by 2.
  EXPECT_NEAR(r.syncLateness.max_us, 0.0, 1e-9);
}

TEST(BenchTiming, TheLastOpenCycleIsNotAMissingResponse) {
  auto v = stream(20, [](int) { return 0; }, [](int k) { return k == 19 ? -1 : 2'000'000; });
  const auto r = t::analyseTiming(v, {});
  EXPECT_EQ(r.responses, 19u);
  EXPECT_EQ(r.responseMissing, 0u);
}

TEST(BenchTiming, StatsOfOneToThousand) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(static_cast<double>(i));
  const auto s = t::seriesStats(v);
  EXPECT_DOUBLE_EQ(s.min_us, 1.0);
  EXPECT_DOUBLE_EQ(s.max_us, 1000.0);
  EXPECT_NEAR(s.p50_us, 500.5, 1e-9);
  EXPECT_NEAR(s.p99_us, 990.01, 1e-9);
  EXPECT_NEAR(s.p999_us, 999.001, 1e-9);
  EXPECT_EQ(s.histogram_1us.size(), 1000u);
  EXPECT_TRUE(t::environmentJson().find("\"kernel\"") != std::string::npos);
}

TEST(BenchTiming, CommandLineOnALogWritesHistograms) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / fmt::format("adcs_timing_{}", ::getpid());
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "bus.log");
    for (const auto& rf : stream(200, [](int k) { return (k % 4) * 5'000; }, [](int) { return 2'500'000; })) {
      f << p::formatCandumpLine(rf.frame, rf.timestamp_ns, "vcan0") << "\n";
    }
  }
  const std::string exe = ADCS_BENCH_TOOLS_EXE;
  const std::string cmd = fmt::format("{} timing --log {} --histograms {} > {}", exe, (dir / "bus.log").string(),
                                      (dir / "h").string(), (dir / "out.txt").string());
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream out(dir / "out.txt");
  std::stringstream ss;
  ss << out.rdbuf();
  EXPECT_NE(ss.str().find("fsw latency SYNC->0x213"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("environment: Linux"), std::string::npos);
  std::ifstream h(dir / "h" / "response_latency.csv");
  std::string header, row;
  std::getline(h, header);
  std::getline(h, row);
  EXPECT_EQ(header, "bin_us,count");
  EXPECT_EQ(row, "2500,200");
  EXPECT_EQ(std::system((exe + " timing --help | grep -q Examples").c_str()), 0);
  fs::remove_all(dir);
}
