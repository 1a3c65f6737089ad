// busload: frame lengths (nominal, exact stuffing, worst case), CRC-15, per-ID rates and the total load,
// checked against hand counts, the CRC catalogue and the ICD schedule's own load computation.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include <fmt/format.h>

#include "adcs/bench/tools/busload.hpp"
#include "adcs/protocol/frame_text.hpp"
#include "adcs/protocol/schedule.hpp"

namespace t = adcs::bench::tools;
namespace p = adcs::protocol;

namespace {
p::CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t fill = 0, bool ext = false) {
  p::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.extended = ext;
  for (std::uint8_t i = 0; i < dlc && i < 8; ++i) f.data[i] = fill;
  return f;
}
}  // namespace

TEST(BenchBusload, NominalAndWorstCaseLengths) {
  // 11-bit: 47 + 8n and 55 + 10n (Davis et al. 2007 eq. (2)); 29-bit: 67 + 8n and 80 + 10n.
  EXPECT_EQ(t::nominalBits(frame(0x80, 1)), 55u);
  EXPECT_EQ(t::nominalBits(frame(0x191, 8)), 111u);
  EXPECT_EQ(t::worstCaseBits(frame(0x80, 0)), 55u);
  EXPECT_EQ(t::worstCaseBits(frame(0x80, 1)), 65u);
  EXPECT_EQ(t::worstCaseBits(frame(0x191, 8)), 135u);
  EXPECT_EQ(t::nominalBits(frame(0x1234567, 8, 0, true)), 131u);
  EXPECT_EQ(t::worstCaseBits(frame(0x1234567, 8, 0, true)), 160u);
  EXPECT_EQ(t::worstCaseBits(frame(0x1234567, 0, 0, true)), 80u);
}

TEST(BenchBusload, Crc15CatalogueCheckValue) {
  // CRC-15/CAN check value over ASCII "123456789" is 0x059E (Greg Cook's CRC catalogue).
  std::vector<std::uint8_t> bits;
  for (char c : std::string("123456789")) {
    for (int i = 7; i >= 0; --i) bits.push_back(static_cast<std::uint8_t>((static_cast<unsigned>(c) >> i) & 1u));
  }
  EXPECT_EQ(t::crc15(bits), 0x059E);
}

TEST(BenchBusload, ExactStuffingOfAnAllDominantFrame) {
  // ID 0, DLC 0: SOF + 11 ID + RTR + IDE + r0 + 4 DLC + 15 CRC (CRC of zeros = 0) = 34 dominant bits, a stuff bit
  // after every 5 (the stuff bit starts a recessive run of one) -> 6 stuff bits; + 13 unstuffed tail bits.
  EXPECT_EQ(t::exactBits(frame(0, 0)), 34u + 6u + 13u);
}

TEST(BenchBusload, ExactLiesBetweenNominalAndWorstCaseForRandomFrames) {
  std::mt19937 g(1234);
  for (int k = 0; k < 20000; ++k) {
    p::CanFrame f;
    f.extended = (k % 5) == 0;
    f.id = f.extended ? (g() & 0x1FFFFFFFu) : (g() & 0x7FFu);
    f.dlc = static_cast<std::uint8_t>(g() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>((k % 3) == 0 ? ((g() & 1) ? 0xFF : 0x00) : g());
    const auto e = t::exactBits(f);
    ASSERT_GE(e, t::nominalBits(f));
    ASSERT_LE(e, t::worstCaseBits(f)) << k;
  }
}

TEST(BenchBusload, MeterRatesAndLoadOfAKnownStream) {
  // 100 s: SYNC (DLC 1) and one 8-byte frame at 10 Hz, one 8-byte frame at 1 Hz; 1 Mbit/s.
  t::BusLoadMeter m;
  for (int c = 0; c < 1000; ++c) {
    const std::int64_t ts = static_cast<std::int64_t>(c) * 100'000'000;
    m.add(frame(0x080, 1, 1), ts);
    m.add(frame(0x191, 8, 0x55), ts + 1000);
    if (c % 10 == 0) m.add(frame(0x194, 8, 0x0F), ts + 2000);
  }
  p::CanFrame err = frame(0x004, 8);
  err.error = true;
  m.add(err, 50'000'000);
  const auto r = m.report(1e6, 100.0);
  ASSERT_EQ(r.ids.size(), 3u);
  EXPECT_EQ(r.frames, 2100u);
  EXPECT_EQ(r.errorFrames, 1u);
  EXPECT_EQ(r.ids[0].id, 0x080u);
  EXPECT_EQ(r.ids[0].name, "sync");
  EXPECT_NEAR(r.ids[0].rate_Hz, 10.0, 1e-12);
  EXPECT_NEAR(r.ids[2].rate_Hz, 1.0, 1e-12);
  EXPECT_NEAR(r.worstLoad, (10.0 * 65 + 10.0 * 135 + 1.0 * 135) / 1e6, 1e-12);
  EXPECT_NEAR(r.nominalLoad, (10.0 * 55 + 10.0 * 111 + 1.0 * 111) / 1e6, 1e-12);
  EXPECT_GT(r.exactLoad, r.nominalLoad);
  EXPECT_LT(r.exactLoad, r.worstLoad);
  // Without an explicit duration: the span of the timestamps (0 .. the last 0x191 at 99.9 s + 1 us).
  const auto span = m.report(1e6);
  EXPECT_NEAR(span.duration_s, 99.900001, 1e-9);
}

TEST(BenchBusload, MeasuredLoadOfTheIcdScheduleMatchesTheScheduleComputation) {
  // A log that sends every cyclic frame of protocol::icdSchedule() at its rate for 60 s must measure the
  // load adcs-icd busload predicts from the schedule table (protocol::busLoad, cyclic part).
  t::BusLoadMeter m;
  const double T = 60.0;
  for (const auto& s : p::icdSchedule()) {
    if (s.sporadic) continue;
    const int n = static_cast<int>(std::lround(s.rate_Hz * T));
    for (int k = 0; k < n; ++k) {
      m.add(frame(s.cobId, s.dlc, 0xA5), static_cast<std::int64_t>(k * 1e9 / s.rate_Hz));
    }
  }
  const auto r = m.report(250'000.0, T);
  const auto expected = p::busLoad(p::icdSchedule(), 250'000.0, false);
  EXPECT_NEAR(r.worstLoad, expected.fraction, 1e-12);
}

TEST(BenchBusload, CommandLineOnALog) {
  const auto path = std::filesystem::temp_directory_path() / fmt::format("adcs_busload_{}.log", ::getpid());
  {
    std::ofstream f(path);
    for (int c = 0; c < 200; ++c) {
      const std::int64_t ts = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(c) * 100'000'000;
      f << p::formatCandumpLine(frame(0x080, 1, static_cast<std::uint8_t>(c % 240 + 1)), ts, "vcan0") << "\n";
      f << p::formatCandumpLine(frame(0x213, 8, 0x10), ts + 3'000'000, "vcan0") << "\n";
    }
  }
  const std::string exe = ADCS_BENCH_TOOLS_EXE;
  auto sh = [](const std::string& cmd) { return std::system(cmd.c_str()); };
  EXPECT_EQ(sh(exe + " busload --log " + path.string() + " --bitrate 250000 | grep -q 'mtq_command'"), 0);
  EXPECT_EQ(sh(exe + " busload --log " + path.string() + " --bitrate 250000 --json | grep -q '\"load_worst\"'"), 0);
  EXPECT_NE(sh(exe + " busload --log " + path.string() + " --bitrate 250000 --limit 0.001 >/dev/null 2>&1"), 0);
  EXPECT_NE(sh(exe + " busload --bitrate 250000 >/dev/null 2>&1"), 0);
  EXPECT_EQ(sh(exe + " busload --help | grep -q Examples"), 0);
  std::filesystem::remove(path);
}
