// candump -L log: golden lines in can-utils lib.c spelling, round trips, bad lines, and python-can's
// CanutilsLogReader reading what we write (an independent implementation).
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/candump_log.hpp"

namespace adcs::protocol::transport {
namespace {

CanFrame make(std::uint32_t id, std::vector<std::uint8_t> bytes, bool ext = false) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

TEST(TransportCandump, GoldenLines) {
  EXPECT_EQ(formatLogLine({1'700'000'000'123'456'789, "vcan0", make(0x123, {0xDE, 0xAD, 0xBE, 0xEF})}),
            "(1700000000.123456) vcan0 123#DEADBEEF");
  EXPECT_EQ(formatLogLine({5'000'001'000, "can0", make(0x80, {})}), "(0000000005.000001) can0 080#");
  EXPECT_EQ(formatFrame(make(0x1ABCDEF, {0x01}, true)), "01ABCDEF#01");
  CanFrame rtr = make(0x701, {});
  rtr.rtr = true;
  EXPECT_EQ(formatFrame(rtr), "701#R");
  rtr.dlc = 1;
  EXPECT_EQ(formatFrame(rtr), "701#R1");
  CanFrame err = make(0x004, {0, 0x04, 0, 0, 0, 0, 0, 0});
  err.error = true;  // CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING
  EXPECT_EQ(formatFrame(err), "20000004#0004000000000000");
  CanFrame dlc12 = make(0x100, {1, 2, 3, 4, 5, 6, 7, 8});
  dlc12.dlc = 12;
  EXPECT_EQ(formatFrame(dlc12), "100#0102030405060708_C");
}

TEST(TransportCandump, ParsesWhatCandumpWrites) {
  auto r = parseLogLine("(1700000000.123456) vcan0 123#DEADBEEF");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->timestamp_ns, 1'700'000'000'123'456'000);
  EXPECT_EQ(r->interface, "vcan0");
  EXPECT_EQ(r->frame, make(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  // Trailing direction field of newer candump / python-can, lowercase hex, '.' separators.
  r = parseLogLine("(1700000000.5) can1 1abcdef0#0a.0b R\r\n");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->timestamp_ns, 1'700'000'000'500'000'000);
  EXPECT_EQ(r->frame, make(0x1ABCDEF0, {0x0A, 0x0B}, true));
  r = parseLogLine("(0.000001) vcan0 20000080#0000000000000000");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->frame.error);
  EXPECT_EQ(r->frame.id, 0x80u);
  r = parseLogLine("(1.0) vcan0 7FF#R8");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->frame.rtr);
  EXPECT_EQ(r->frame.dlc, 8);
}

TEST(TransportCandump, RoundTripEveryKind) {
  std::vector<LogRecord> records;
  for (std::uint32_t i = 0; i < 200; ++i) {
    CanFrame f = make(i * 10 % 0x800, {});
    f.dlc = static_cast<std::uint8_t>(i % 9);
    for (std::size_t k = 0; k < 8; ++k) f.data[k] = k < f.dlc ? static_cast<std::uint8_t>(i * 31 + k) : 0;
    if (i % 7 == 0) { f.extended = true; f.id = i * 0x1234567u % 0x2000'0000u; }
    if (i % 11 == 0) { f.rtr = true; f.data = {}; }
    if (i % 13 == 0) { f = make(0x4 | (i << 4), {0, 1, 2, 3, 4, 5, 6, 7}); f.error = true; }
    records.push_back({1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 100'001'000, "vcan0", f});
  }
  std::stringstream ss;
  CandumpLogWriter w(ss);
  for (const auto& r : records) w.write(r);
  EXPECT_EQ(w.written(), records.size());
  CandumpLogReader reader(ss);
  for (const auto& want : records) {
    auto got = reader.next();
    ASSERT_TRUE(got && *got) << (got && !*got ? (*got).error().message : "eof");
    EXPECT_EQ((*got)->frame, want.frame);
    EXPECT_EQ((*got)->timestamp_ns, want.timestamp_ns);
    EXPECT_EQ((*got)->interface, want.interface);
  }
  EXPECT_FALSE(reader.next());
}

TEST(TransportCandump, BadLinesAreTypedErrorsWithLineNumbers) {
  const std::vector<std::pair<std::string, LogErrc>> bad = {
      {"1700000000.1 vcan0 123#00", LogErrc::BadTimestamp},
      {"(1700000000) vcan0 123#00", LogErrc::BadTimestamp},
      {"(17x0.1) vcan0 123#00", LogErrc::BadTimestamp},
      {"(1.1234567890) vcan0 123#00", LogErrc::BadTimestamp},
      {"(1.1 vcan0 123#00", LogErrc::BadTimestamp},
      {"(1.1)vcan0 123#00", LogErrc::BadInterface},
      {"(1.1) vcan0", LogErrc::BadInterface},
      {"(1.1) averyveryverylongname 123#00", LogErrc::BadInterface},
      {"(1.1) vcan0 12#00", LogErrc::BadId},
      {"(1.1) vcan0 1234#00", LogErrc::BadId},
      {"(1.1) vcan0 800#00", LogErrc::BadId},
      {"(1.1) vcan0 G23#00", LogErrc::BadId},
      {"(1.1) vcan0 123", LogErrc::BadId},
      {"(1.1) vcan0 C0000000#00", LogErrc::BadId},
      {"(1.1) vcan0 123#0", LogErrc::BadData},
      {"(1.1) vcan0 123#GG", LogErrc::BadData},
      {"(1.1) vcan0 123#000102030405060708", LogErrc::BadData},
      {"(1.1) vcan0 123#R9", LogErrc::BadData},
      {"(1.1) vcan0 123#RX", LogErrc::BadData},
      {"(1.1) vcan0 123#00_C", LogErrc::BadData},
      {"(1.1) vcan0 123#0102030405060708_3", LogErrc::BadData},
      {"(1.1) vcan0 20000004#R", LogErrc::BadData},
      {"(1.1) vcan0 123##0DEAD", LogErrc::CanFdNotSupported},
      {"   ", LogErrc::Empty},
  };
  for (const auto& [line, code] : bad) {
    auto r = parseLogLine(line);
    ASSERT_FALSE(r) << line;
    EXPECT_EQ(r.error().code, code) << line << ": " << r.error().message;
  }
  std::stringstream ss("# comment\n\n(1.000001) vcan0 080#\n(1.1) vcan0 12#00\n(2.000002) vcan0 081#01\n");
  CandumpLogReader reader(ss);
  auto a = reader.next();
  ASSERT_TRUE(a && *a);
  auto b = reader.next();
  ASSERT_TRUE(b && !*b);
  EXPECT_EQ(b->error().lineNumber, 4u);
  auto c = reader.next();  // reading goes on after a bad line
  ASSERT_TRUE(c && *c);
  EXPECT_EQ((*c)->frame.id, 0x81u);
  EXPECT_FALSE(reader.next());
}

// python-can 4.x (Debian python3-can) CanutilsLogReader reads our file; the script prints one line per
// message, compared here field by field. python-can recognises error frames only with CAN_ERR_BUSERROR.
TEST(TransportCandump, PythonCanReadsWhatWeWrite) {
  const std::string path = ::testing::TempDir() + "adcs_transport_pycan.log";
  std::vector<LogRecord> records;
  records.push_back({1'700'000'000'123'456'000, "vcan0", make(0x123, {0xDE, 0xAD, 0xBE, 0xEF})});
  records.push_back({1'700'000'000'223'456'000, "vcan0", make(0x080, {})});
  records.push_back({1'700'000'000'323'456'000, "vcan0", make(0x1ABCDEF, {1, 2, 3, 4, 5, 6, 7, 8}, true)});
  CanFrame rtr = make(0x701, {});
  rtr.rtr = true;
  rtr.dlc = 1;
  records.push_back({1'700'000'000'423'456'000, "vcan0", rtr});
  CanFrame err = make(0x080, {0, 0, 0, 0, 0, 0, 0, 0});  // CAN_ERR_BUSERROR
  err.error = true;
  records.push_back({1'700'000'000'523'456'000, "vcan0", err});
  {
    std::ofstream out(path);
    CandumpLogWriter w(out);
    for (const auto& r : records) w.write(r);
  }
  const std::string cmd = "/usr/bin/python3 " ADCS_TRANSPORT_TEST_DIR "/read_with_python_can.py " + path + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ASSERT_EQ(::pclose(p), 0) << out;
  const std::string want =
      "1700000000.123456 123 std data 4 DEADBEEF\n"
      "1700000000.223456 80 std data 0 \n"
      "1700000000.323456 1ABCDEF ext data 8 0102030405060708\n"
      "1700000000.423456 701 std rtr 1 \n"
      "1700000000.523456 error\n";
  EXPECT_EQ(out, want);
}

}  // namespace
}  // namespace adcs::protocol::transport

namespace adcs::protocol::transport {
namespace {

// can-utils' own log reader (log2long parses each line with lib.c's parse_canframe) reads what we
// write: the long form it prints names each frame's id, DLC, data, RTR and error nature.
TEST(TransportCandump, CanUtilsLog2longReadsWhatWeWrite) {
  const std::string path = ::testing::TempDir() + "adcs_transport_log2long.log";
  {
    std::ofstream out(path);
    CandumpLogWriter w(out);
    w.write(1'700'000'000'123'456'000, "vcan0", make(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
    w.write(1'700'000'000'223'456'000, "vcan0", make(0x1ABCDEF0, {0x01, 0x02}, true));
    CanFrame rtr = make(0x701, {});
    rtr.rtr = true;
    w.write(1'700'000'000'323'456'000, "vcan0", rtr);
    CanFrame err = make(0x080, {0, 0, 0, 0, 0, 0, 0, 0});
    err.error = true;
    w.write(1'700'000'000'423'456'000, "vcan0", err);
    w.write(1'700'000'000'523'456'000, "vcan0", make(0x080, {}));
  }
  const std::string cmd = "log2long < " + path + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::vector<std::string> lines;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) lines.emplace_back(buf.data());
  ASSERT_EQ(::pclose(p), 0);
  ASSERT_EQ(lines.size(), 5u);
  auto squash = [](std::string s) {  // compare without log2long's column padding
    std::string out;
    for (char c : s) {
      if (c == '\n') continue;
      if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
      out.push_back(c);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  };
  EXPECT_EQ(squash(lines[0]), "(1700000000.123456) vcan0 123 [4] DE AD BE EF '....'");
  EXPECT_EQ(squash(lines[1]), "(1700000000.223456) vcan0 1ABCDEF0 [2] 01 02 '..'");
  EXPECT_EQ(squash(lines[2]), "(1700000000.323456) vcan0 701 [0] remote request");
  EXPECT_EQ(squash(lines[3]), "(1700000000.423456) vcan0 20000080 [8] 00 00 00 00 00 00 00 00 ERRORFRAME");
  EXPECT_EQ(squash(lines[4]), "(1700000000.523456) vcan0 080 [0] ''");
}

}  // namespace
}  // namespace adcs::protocol::transport
