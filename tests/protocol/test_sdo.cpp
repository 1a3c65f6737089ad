// SDO: frame codec golden bytes (CiA 301), server and client state machines against each other and
// against hand-crafted bad sequences (toggle errors, truncated/oversized transfers, aborts, timeouts).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/object_dictionary.hpp"
#include "adcs/protocol/sdo_client.hpp"
#include "adcs/protocol/sdo_server.hpp"
#include "test_helpers.hpp"

namespace adcs::protocol {
namespace {

using test::frameOf;
constexpr std::int64_t kMs = 1'000'000;

const std::string kIss1 = "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927";
const std::string kIss2 = "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537";

// Parameter storage of a pretend flight app: bytes per (index, sub).
class FakeStore : public OdHandler {
 public:
  std::map<std::pair<int, int>, std::vector<std::uint8_t>> values;
  int writes = 0;
  std::vector<std::uint8_t>& at(int index, int sub) { return values[std::make_pair(index, sub)]; }
  tl::expected<std::size_t, SdoAbortCode> read(const OdEntry& e, std::span<std::uint8_t> out) override {
    auto it = values.find({e.index, e.subindex});
    if (it == values.end()) {
      const std::size_t n = odTypeSize(e.type);
      std::fill_n(out.begin(), n, std::uint8_t{0});
      return n;
    }
    std::copy(it->second.begin(), it->second.end(), out.begin());
    return it->second.size();
  }
  tl::expected<void, SdoAbortCode> write(const OdEntry& e, std::span<const std::uint8_t> v) override {
    ++writes;
    auto key = std::make_pair(int{e.index}, int{e.subindex});
    if (e.index == od::kTleUpload.index && e.subindex == od::kTleUpload.subindex) key.second = od::kTleActive.subindex;
    values[key] = std::vector<std::uint8_t>(v.begin(), v.end());
    return {};
  }
};

class ProtocolSdo : public ::testing::Test {
 protected:
  FakeStore store;
  SdoServer server{NodeId::Adcs, adcsObjectDictionary(), store};
  SdoClient client{NodeId::Adcs};
  std::int64_t now = 0;
  int exchanged = 0;

  // Run a started transfer to its end through the server.
  SdoClientStep run(CanFrame first) {
    std::optional<CanFrame> req = first;
    SdoClientStep step;
    while (req) {
      ++exchanged;
      now += kMs;
      auto resp = server.onFrame(*req, now);
      if (!resp) return client.poll(now + 2'000 * kMs);
      step = client.onFrame(*resp, now);
      req = step.toSend;
      if (step.state != SdoTransferState::InProgress) {
        if (req) server.onFrame(*req, now);  // deliver our abort too
        break;
      }
    }
    return step;
  }
  SdoClientStep download(SdoAddress a, std::span<const std::uint8_t> bytes) {
    auto f = client.startDownload(a, bytes, now);
    EXPECT_TRUE(f.has_value());
    return run(*f);
  }
  SdoClientStep downloadText(SdoAddress a, const std::string& s) {
    return download(a, std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  }
  SdoClientStep upload(SdoAddress a) {
    auto f = client.startUpload(a, now);
    EXPECT_TRUE(f.has_value());
    return run(*f);
  }
  CanFrame request(const SdoClientPdu& p) { return makeSdoRequestFrame(NodeId::Adcs, p); }
  SdoServerPdu reply(const CanFrame& req) {
    auto r = server.onFrame(req, now);
    EXPECT_TRUE(r.has_value());
    EXPECT_EQ(r->id, 0x590u);
    auto p = decodeSdoServerPdu(r->data);
    EXPECT_TRUE(p.has_value());
    return p ? *p : SdoServerPdu{};
  }
  std::uint32_t abortCodeOf(const CanFrame& req) {
    const auto p = reply(req);
    EXPECT_TRUE(std::holds_alternative<SdoAbortTransfer>(p));
    return std::holds_alternative<SdoAbortTransfer>(p) ? std::get<SdoAbortTransfer>(p).code : 0;
  }
};

TEST(ProtocolSdoFrames, GoldenCiA301Bytes) {
  // Expedited download of 1 byte to 0x2000:00 = 0x2F (ccs 1, n 3, e, s).
  SdoInitiateDownload d{{0x2000, 0}, true, true, 1, {0x02, 0, 0, 0}};
  EXPECT_EQ(formatFrameText(makeSdoRequestFrame(NodeId::Adcs, d)), "610#2F00200002000000");
  // Segmented download initiate of 139 bytes: 0x21, size in bytes 4..7.
  SdoInitiateDownload s{{0x3100, 1}, false, true, 139, {}};
  EXPECT_EQ(formatFrameText(makeSdoRequestFrame(NodeId::Adcs, s)), "610#210031018B000000");
  EXPECT_EQ(formatFrameText(makeSdoResponseFrame(NodeId::Adcs, SdoInitiateDownloadResponse{{0x3100, 1}})),
            "590#6000310100000000");
  // Last segment, toggle 1, 6 bytes: 0x10 | (1 << 1) | 1 = 0x13.
  SdoDownloadSegment seg{true, true, 6, {1, 2, 3, 4, 5, 6, 0}};
  EXPECT_EQ(formatFrameText(makeSdoRequestFrame(NodeId::Adcs, seg)), "610#1301020304050600");
  // Upload initiate and an expedited 4-byte answer (0x43).
  EXPECT_EQ(formatFrameText(makeSdoRequestFrame(NodeId::Adcs, SdoInitiateUpload{{0x1000, 0}})), "610#4000100000000000");
  SdoInitiateUploadResponse u{{0x1000, 0}, true, true, 4, {0x91, 0x01, 0x0F, 0x00}};
  EXPECT_EQ(formatFrameText(makeSdoResponseFrame(NodeId::Adcs, u)), "590#43001000910"
                                                                     "10F00");
  // Abort 0x06020000 (object does not exist).
  SdoAbortTransfer a{{0x5555, 0}, toRaw(SdoAbortCode::ObjectDoesNotExist)};
  EXPECT_EQ(formatFrameText(makeSdoResponseFrame(NodeId::Adcs, a)), "590#8055550000000206");
  // Decoding round-trips all of them.
  EXPECT_EQ(std::get<SdoInitiateDownload>(*decodeSdoClientPdu(frameOf("610#2F00200002000000").data)), d);
  EXPECT_EQ(std::get<SdoDownloadSegment>(*decodeSdoClientPdu(frameOf("610#1301020304050600").data)), seg);
  EXPECT_EQ(std::get<SdoAbortTransfer>(*decodeSdoServerPdu(frameOf("590#8055550000000206").data)), a);
}

TEST(ProtocolSdoFrames, ExpeditedBytesBeyondTheSizeAreNotData) {
  // Regression (found by fuzz_protocol_decode): n = 1 means byte 7 carries no data; decoding must not
  // keep it, so that decode(encode(decode(x))) == decode(x).
  const auto p = decodeSdoServerPdu(frameOf("590#4700F2FF81000111").data);
  ASSERT_TRUE(p.has_value());
  const auto& r = std::get<SdoInitiateUploadResponse>(*p);
  EXPECT_EQ(r.size, 3u);
  EXPECT_EQ(r.data, (std::array<std::uint8_t, 4>{0x81, 0x00, 0x01, 0x00}));
  EXPECT_EQ(decodeSdoServerPdu(encodeSdoServerPdu(*p)), p);
}

TEST(ProtocolSdoFrames, ReservedAndUnsupportedCommands) {
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#C000000000000000").data).error().code, SdoFrameErrc::UnsupportedCommand);  // block upload
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#A000000000000000").data).error().code, SdoFrameErrc::UnsupportedCommand);
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#E000000000000000").data).error().code, SdoFrameErrc::UnsupportedCommand);
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#3F00200000000000").data).error().code, SdoFrameErrc::ReservedBits);  // x bit
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#2500200000000000").data).error().code, SdoFrameErrc::ReservedBits);  // n without e
  EXPECT_EQ(decodeSdoClientPdu(frameOf("610#4100200000000000").data).error().code, SdoFrameErrc::ReservedBits);
  EXPECT_EQ(decodeSdoServerPdu(frameOf("590#6100200000000000").data).error().code, SdoFrameErrc::ReservedBits);
}

TEST_F(ProtocolSdo, ExpeditedWriteAndReadBack) {
  const std::uint8_t nominal = 2;
  auto s = download(od::kModeRequest, std::span(&nominal, 1));
  EXPECT_EQ(s.state, SdoTransferState::Completed);
  EXPECT_EQ(store.at(0x2000, 0), std::vector<std::uint8_t>{2});
  s = upload(od::kModeRequest);
  ASSERT_EQ(s.state, SdoTransferState::Completed);
  ASSERT_EQ(client.uploadedData().size(), 1u);
  EXPECT_EQ(client.uploadedData()[0], 2);
  EXPECT_EQ(server.counters().completedDownloads, 1u);
  EXPECT_EQ(server.counters().completedUploads, 1u);
}

TEST_F(ProtocolSdo, ConstEntriesAnsweredFromTheTable) {
  auto s = upload({0x2100, 0});
  ASSERT_EQ(s.state, SdoTransferState::Completed);
  EXPECT_EQ(client.uploadedData()[0], 12);
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, ScaledParameterThroughPhysicalHelpers) {
  const OdEntry* kp = findOdEntry(adcsObjectDictionary(), {od::kControllerParams, 2});
  ASSERT_NE(kp, nullptr);
  auto raw = odRawFromPhysical(*kp, 161e-5);  // JNANAM Kp_gain y
  ASSERT_TRUE(raw.has_value());
  EXPECT_EQ(*raw, 1'610'000);
  std::array<std::uint8_t, 8> b{};
  ASSERT_EQ(*odBytesFromRaw(*kp, *raw, b), 4u);
  ASSERT_EQ(download({od::kControllerParams, 2}, std::span(b.data(), 4)).state, SdoTransferState::Completed);
  ASSERT_EQ(upload({od::kControllerParams, 2}).state, SdoTransferState::Completed);
  EXPECT_NEAR(odPhysicalFromRaw(*kp, *odRawFromBytes(*kp, client.uploadedData())), 161e-5, 1e-15);
  EXPECT_EQ(odRawFromPhysical(*kp, -1.0).error(), SdoAbortCode::ValueTooLow);
}

TEST_F(ProtocolSdo, SegmentedTleUploadReplacesTheActiveOneAndReadsBack) {
  const std::string tle = kIss1 + "\n" + kIss2 + "\n";
  ASSERT_EQ(tle.size(), 140u);
  auto s = downloadText(od::kTleUpload, tle);
  ASSERT_EQ(s.state, SdoTransferState::Completed) << (s.abortCode ? describe(static_cast<SdoAbortCode>(*s.abortCode)) : "");
  EXPECT_EQ(exchanged, 1 + 20);  // initiate + ceil(140 / 7) segments
  const auto& stored = store.at(0x3100, 2);
  EXPECT_EQ(std::string(stored.begin(), stored.end()), tle);
  s = upload(od::kTleActive);
  ASSERT_EQ(s.state, SdoTransferState::Completed);
  const auto got = client.uploadedData();
  EXPECT_EQ(std::string(got.begin(), got.end()), tle);
}

TEST_F(ProtocolSdo, TleWithBadChecksumIsRefusedAndTheActiveOneKept) {
  store.at(0x3100, 2) = {'o', 'l', 'd'};
  std::string bad = kIss1 + "\n" + kIss2;
  bad[68] = '0';  // wrong checksum on line 1
  auto s = downloadText(od::kTleUpload, bad);
  EXPECT_EQ(s.state, SdoTransferState::Aborted);
  EXPECT_TRUE(s.abortedByServer);
  EXPECT_EQ(*s.abortCode, toRaw(SdoAbortCode::InvalidValue));
  EXPECT_EQ(store.writes, 0);
  EXPECT_EQ(store.at(0x3100, 2), (std::vector<std::uint8_t>{'o', 'l', 'd'}));
}

TEST_F(ProtocolSdo, AccessSizeAndRangeAborts) {
  const std::uint8_t five = 5;
  EXPECT_EQ(*download(od::kModeRequest, std::span(&five, 1)).abortCode, toRaw(SdoAbortCode::ValueTooHigh));
  const std::uint8_t one = 1;
  EXPECT_EQ(*download(od::kCurrentMode, std::span(&one, 1)).abortCode, toRaw(SdoAbortCode::ReadOnly));
  EXPECT_EQ(*download(od::kDeviceType, std::span(&one, 1)).abortCode, toRaw(SdoAbortCode::ReadOnly));
  EXPECT_EQ(*upload(od::kTleUpload).abortCode, toRaw(SdoAbortCode::WriteOnly));
  EXPECT_EQ(*upload({0x5555, 0}).abortCode, toRaw(SdoAbortCode::ObjectDoesNotExist));
  EXPECT_EQ(*upload({0x2000, 9}).abortCode, toRaw(SdoAbortCode::SubindexDoesNotExist));
  const std::uint8_t two[2] = {1, 0};
  EXPECT_EQ(*download(od::kModeRequest, std::span(two, 2)).abortCode, toRaw(SdoAbortCode::LengthTooHigh));
  EXPECT_EQ(*download({0x2100, 1}, std::span(two, 2)).abortCode, toRaw(SdoAbortCode::LengthTooLow));
  const std::uint8_t zeroTimeout[2] = {0, 0};  // sensorTimeout minimum is 1 ms
  EXPECT_EQ(*download({0x2120, 5}, std::span(zeroTimeout, 2)).abortCode, toRaw(SdoAbortCode::ValueTooLow));
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, ToggleErrorAbortsTheDownload) {
  auto first = reply(request(SdoInitiateDownload{od::kTleUpload, false, true, 14, {}}));
  ASSERT_TRUE(std::holds_alternative<SdoInitiateDownloadResponse>(first));
  auto ok = reply(request(SdoDownloadSegment{false, false, 7, {}}));
  ASSERT_TRUE(std::holds_alternative<SdoDownloadSegmentResponse>(ok));
  // Second segment must carry toggle 1: repeat toggle 0.
  EXPECT_EQ(abortCodeOf(request(SdoDownloadSegment{false, true, 7, {}})), toRaw(SdoAbortCode::ToggleBitNotAlternated));
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, ToggleErrorAbortsTheUpload) {
  store.at(0x3100, 2) = std::vector<std::uint8_t>(kIss1.begin(), kIss1.end());
  ASSERT_TRUE(std::holds_alternative<SdoInitiateUploadResponse>(reply(request(SdoInitiateUpload{od::kTleActive}))));
  ASSERT_TRUE(std::holds_alternative<SdoUploadSegment>(reply(request(SdoUploadSegmentRequest{false}))));
  EXPECT_EQ(abortCodeOf(request(SdoUploadSegmentRequest{false})), toRaw(SdoAbortCode::ToggleBitNotAlternated));
}

TEST_F(ProtocolSdo, TruncatedSegmentedTransfer) {
  // Declares 140 bytes, ends (c = 1) after 14.
  reply(request(SdoInitiateDownload{od::kTleUpload, false, true, 140, {}}));
  reply(request(SdoDownloadSegment{false, false, 7, {}}));
  EXPECT_EQ(abortCodeOf(request(SdoDownloadSegment{true, true, 7, {}})), toRaw(SdoAbortCode::LengthTooLow));
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, OversizedSegmentedTransfers) {
  // Declared size beyond the entry (141 max).
  EXPECT_EQ(abortCodeOf(request(SdoInitiateDownload{od::kTleUpload, false, true, 300, {}})), toRaw(SdoAbortCode::LengthTooHigh));
  // Declared 10, sends 14.
  reply(request(SdoInitiateDownload{od::kTleUpload, false, true, 10, {}}));
  reply(request(SdoDownloadSegment{false, false, 7, {}}));
  EXPECT_EQ(abortCodeOf(request(SdoDownloadSegment{true, true, 7, {}})), toRaw(SdoAbortCode::LengthTooHigh));
  // Size not indicated, keeps sending past 141 bytes.
  reply(request(SdoInitiateDownload{od::kTleUpload, false, false, 0, {}}));
  bool t = false;
  std::uint32_t code = 0;
  for (int i = 0; i < 30 && code == 0; ++i, t = !t) {
    const auto p = reply(request(SdoDownloadSegment{t, false, 7, {}}));
    if (std::holds_alternative<SdoAbortTransfer>(p)) code = std::get<SdoAbortTransfer>(p).code;
  }
  EXPECT_EQ(code, toRaw(SdoAbortCode::LengthTooHigh));
  // Segmented download to a 1-byte numeric entry.
  EXPECT_EQ(abortCodeOf(request(SdoInitiateDownload{od::kModeRequest, false, true, 8, {}})), toRaw(SdoAbortCode::LengthTooHigh));
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, AbortedByTheClientMidTransfer) {
  reply(request(SdoInitiateDownload{od::kTleUpload, false, true, 140, {}}));
  reply(request(SdoDownloadSegment{false, false, 7, {}}));
  EXPECT_FALSE(server.onFrame(request(SdoAbortTransfer{od::kTleUpload, toRaw(SdoAbortCode::GeneralError)}), now));
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(server.counters().abortsReceived, 1u);
  // A segment after the abort is out of sequence.
  EXPECT_EQ(abortCodeOf(request(SdoDownloadSegment{true, true, 7, {}})), toRaw(SdoAbortCode::InvalidCommand));
  EXPECT_EQ(store.writes, 0);
}

TEST_F(ProtocolSdo, ServerTimesOutAnIdleTransfer) {
  reply(request(SdoInitiateDownload{od::kTleUpload, false, true, 140, {}}));
  EXPECT_FALSE(server.poll(now + kSdoDefaultTimeout_ns).has_value());  // exactly at the limit: still alive
  auto a = server.poll(now + kSdoDefaultTimeout_ns + 1);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(std::get<SdoAbortTransfer>(*decodeSdoServerPdu(a->data)).code, toRaw(SdoAbortCode::Timeout));
  EXPECT_EQ(server.counters().timeouts, 1u);
  EXPECT_FALSE(server.busy());
}

TEST_F(ProtocolSdo, ClientTimesOutASilentServer) {
  ASSERT_TRUE(client.startUpload(od::kCurrentMode, 0).has_value());
  EXPECT_EQ(client.poll(kSdoDefaultTimeout_ns).state, SdoTransferState::InProgress);
  auto s = client.poll(kSdoDefaultTimeout_ns + 1);
  EXPECT_EQ(s.state, SdoTransferState::Aborted);
  EXPECT_EQ(*s.abortCode, toRaw(SdoAbortCode::Timeout));
  ASSERT_TRUE(s.toSend.has_value());
  EXPECT_EQ(s.toSend->id, 0x610u);
  EXPECT_FALSE(s.abortedByServer);
}

TEST_F(ProtocolSdo, ClientRejectsAWrongToggleAndOversizedUpload) {
  ASSERT_TRUE(client.startUpload(od::kTleActive, 0).has_value());
  auto s = client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoInitiateUploadResponse{od::kTleActive, false, true, 10, {}}), 1);
  ASSERT_TRUE(s.toSend.has_value());
  s = client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoUploadSegment{true, false, 7, {}}), 2);
  EXPECT_EQ(*s.abortCode, toRaw(SdoAbortCode::ToggleBitNotAlternated));

  ASSERT_TRUE(client.startUpload(od::kTleActive, 3).has_value());
  client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoInitiateUploadResponse{od::kTleActive, false, true, 10, {}}), 4);
  client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoUploadSegment{false, false, 7, {}}), 5);
  s = client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoUploadSegment{true, true, 7, {}}), 6);  // 14 > 10
  EXPECT_EQ(*s.abortCode, toRaw(SdoAbortCode::LengthTooHigh));

  ASSERT_TRUE(client.startUpload(od::kTleActive, 7).has_value());
  client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoInitiateUploadResponse{od::kTleActive, false, true, 10, {}}), 8);
  s = client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoUploadSegment{false, true, 3, {}}), 9);  // 3 < 10
  EXPECT_EQ(*s.abortCode, toRaw(SdoAbortCode::LengthTooLow));
}

TEST_F(ProtocolSdo, ClientReportsAServerAbortAndIgnoresOtherNodes) {
  ASSERT_TRUE(client.startUpload({0x5555, 0}, 0).has_value());
  auto other = makeSdoResponseFrame(NodeId::Gnss, SdoAbortTransfer{{0x5555, 0}, 1});
  EXPECT_EQ(client.onFrame(other, 1).state, SdoTransferState::InProgress);
  auto s = client.onFrame(makeSdoResponseFrame(NodeId::Adcs, SdoAbortTransfer{{0x5555, 0}, toRaw(SdoAbortCode::ObjectDoesNotExist)}), 2);
  EXPECT_EQ(s.state, SdoTransferState::Aborted);
  EXPECT_TRUE(s.abortedByServer);
  EXPECT_FALSE(s.toSend.has_value());
  EXPECT_EQ(client.startDownload(od::kModeRequest, {}, 3).error(), SdoClientErrc::EmptyData);
}

TEST_F(ProtocolSdo, ServerAnswersGarbageWithAbortsAndIgnoresForeignFrames) {
  EXPECT_EQ(abortCodeOf(frameOf("610#C000310100000000")), toRaw(SdoAbortCode::InvalidCommand));  // block transfer
  EXPECT_EQ(abortCodeOf(frameOf("610#6000000000000000")), toRaw(SdoAbortCode::InvalidCommand));  // segment, idle
  EXPECT_FALSE(server.onFrame(frameOf("611#4000200000000000"), now).has_value());                 // other node
  EXPECT_FALSE(server.onFrame(frameOf("610#4000"), now).has_value());                             // short frame
  EXPECT_FALSE(server.onFrame(frameOf("00000610#4000200000000000"), now).has_value());            // extended
  EXPECT_EQ(server.counters().ignoredFrames, 1u);
}

TEST(ProtocolOd, TableIsSortedUniqueAndSelfConsistent) {
  const auto od = adcsObjectDictionary();
  ASSERT_GT(od.size(), 40u);
  for (std::size_t i = 1; i < od.size(); ++i) {
    const auto a = std::pair{od[i - 1].index, od[i - 1].subindex};
    const auto b = std::pair{od[i].index, od[i].subindex};
    EXPECT_LT(a, b) << od[i].name;
  }
  for (const auto& e : od) {
    EXPECT_FALSE(e.name.empty());
    EXPECT_FALSE(e.unit.empty()) << e.name;
    EXPECT_FALSE(e.description.empty()) << e.name;
    if (e.type == OdType::VisibleString) {
      EXPECT_GT(e.maxSize, 0u) << e.name;
      EXPECT_LE(e.maxSize, kSdoMaxObjectSize);
    } else {
      EXPECT_LE(e.minRaw, e.maxRaw) << e.name;
    }
    // Records: sub 0 is a const "highest sub-index" that matches the table.
    if (e.subindex == 0 && e.access == OdAccess::Const && e.index >= 0x2000) {
      int highest = 0;
      for (const auto& x : od) if (x.index == e.index) highest = std::max<int>(highest, x.subindex);
      EXPECT_EQ(e.minRaw, highest) << e.name;
    }
  }
  // The JNANAM default thresholds are representable.
  const OdEntry* trig = findOdEntry(od, {od::kThresholds, 3});
  ASSERT_NE(trig, nullptr);
  EXPECT_EQ(*odRawFromPhysical(*trig, 2.72), 2'720'000);
}

}  // namespace
}  // namespace adcs::protocol
