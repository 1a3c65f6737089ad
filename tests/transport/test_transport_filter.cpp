// CanFilter: the kernel encoding (linux/can.h flag bits) and the software matcher used by the in-memory
// and UDP buses, checked against the CAN_RAW_FILTER rule (frame_id & mask) == (filter_id & mask).
#include <linux/can.h>
#include <linux/can/error.h>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/can_filter.hpp"
#include "adcs/protocol/transport/kernel_frame.hpp"

namespace adcs::protocol::transport {
namespace {

CanFrame std11(std::uint32_t id) { CanFrame f; f.id = id; f.dlc = 1; return f; }
CanFrame ext29(std::uint32_t id) { CanFrame f; f.id = id; f.extended = true; f.dlc = 1; return f; }

TEST(TransportFilter, KernelEncodingUsesLinuxFlagBits) {
  const auto f = CanFilter::standardId(0x181);
  EXPECT_EQ(f.kernelId(), 0x181u);
  EXPECT_EQ(f.kernelMask(), 0x7FFu | CAN_EFF_FLAG | CAN_RTR_FLAG);
  CanFilter e{0x123456, 0x1FFFFFFF, true, false, true, true, true};
  EXPECT_EQ(e.kernelId(), 0x123456u | CAN_EFF_FLAG | CAN_INV_FILTER);
  EXPECT_EQ(e.kernelMask(), CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_EQ(CanFilter::all().kernelMask(), 0u);
}

TEST(TransportFilter, ExactStandardIdRejectsExtendedAliasAndRtr) {
  const auto f = CanFilter::standardId(0x181);
  EXPECT_TRUE(f.matches(std11(0x181)));
  EXPECT_FALSE(f.matches(std11(0x182)));
  EXPECT_FALSE(f.matches(ext29(0x181)));  // 29-bit id with the same low bits: EFF bit in the mask
  CanFrame rtr = std11(0x181);
  rtr.rtr = true;
  EXPECT_FALSE(f.matches(rtr));           // RTR bit in the mask
}

TEST(TransportFilter, WithoutFlagBitsInMaskBothFormatsPass) {
  CanFilter f{0x181, 0x7FF, false, false, false, false, false};
  EXPECT_TRUE(f.matches(std11(0x181)));
  EXPECT_TRUE(f.matches(ext29(0x181)));
  CanFrame rtr = std11(0x181);
  rtr.rtr = true;
  EXPECT_TRUE(f.matches(rtr));
}

TEST(TransportFilter, MaskedBlockAndInversion) {
  const auto tpdo1 = CanFilter::standardMasked(0x180, 0x780);  // COB-IDs 0x180..0x1FF
  EXPECT_TRUE(tpdo1.matches(std11(0x180)));
  EXPECT_TRUE(tpdo1.matches(std11(0x1FF)));
  EXPECT_FALSE(tpdo1.matches(std11(0x200)));
  auto notSync = CanFilter::standardId(0x080);
  notSync.invert = true;
  EXPECT_FALSE(notSync.matches(std11(0x080)));
  EXPECT_TRUE(notSync.matches(std11(0x081)));
}

TEST(TransportFilter, ErrorFramesFollowTheErrorMaskOnly) {
  CanFrame err;
  err.error = true;
  err.id = CAN_ERR_CRTL;  // 0x4
  err.dlc = 8;
  const CanFilter all[] = {CanFilter::all()};
  EXPECT_TRUE(passes(err, all, kAllErrorClasses));
  EXPECT_FALSE(passes(err, all, CAN_ERR_BUSOFF));
  EXPECT_FALSE(passes(err, {}, 0));
  EXPECT_TRUE(passes(err, {}, CAN_ERR_CRTL));
  EXPECT_FALSE(passes(std11(1), {}, kAllErrorClasses));  // no filters: no data frames
  EXPECT_TRUE(passes(std11(1), all, 0));
}

TEST(TransportKernelFrame, ConversionKeepsFlagsAndData) {
  CanFrame f = ext29(0x1ABCDEF);
  f.dlc = 3;
  f.data = {1, 2, 3};
  auto raw = toKernelFrame(f);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->can_id, 0x1ABCDEFu | CAN_EFF_FLAG);
  EXPECT_EQ(raw->len, 3);
  EXPECT_EQ(fromKernelFrame(*raw), f);

  CanFrame r = std11(0x601);
  r.rtr = true;
  r.dlc = 8;
  raw = toKernelFrame(r);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->can_id, 0x601u | CAN_RTR_FLAG);
  EXPECT_EQ(fromKernelFrame(*raw), r);

  CanFrame e;
  e.error = true;
  e.id = CAN_ERR_PROT | CAN_ERR_BUSERROR;
  e.dlc = 8;
  e.data = {0, 0, 0x08, 0, 0, 0, 0, 0};
  raw = toKernelFrame(e);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->can_id, CAN_ERR_FLAG | CAN_ERR_PROT | CAN_ERR_BUSERROR);
  EXPECT_EQ(fromKernelFrame(*raw), e);

  CanFrame long8 = std11(0x100);
  long8.dlc = 12;  // DLC 12 on a classic frame: 8 bytes, len8_dlc = 12
  raw = toKernelFrame(long8);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->len, 8);
  EXPECT_EQ(raw->len8_dlc, 12);
  EXPECT_EQ(fromKernelFrame(*raw).dlc, 12);
}

TEST(TransportKernelFrame, OutOfRangeFramesAreRejected) {
  EXPECT_EQ(toKernelFrame(std11(0x800)).error().code, BusErrc::BadFrame);
  EXPECT_EQ(toKernelFrame(ext29(0x2000'0000)).error().code, BusErrc::BadFrame);
  CanFrame f = std11(1);
  f.dlc = 16;
  EXPECT_EQ(toKernelFrame(f).error().code, BusErrc::BadFrame);
}

}  // namespace
}  // namespace adcs::protocol::transport
