// CanFrame/CanFilter ↔ SocketCAN structs. Filters are checked against the kernel's own match rule
// (can_raw: (id & mask) == (filter_id & mask)) so the "id widths agree" promise is tested end to end.
#include "strata/hal/linux/can_frame_codec.hpp"

#include <gtest/gtest.h>

namespace strata::hal::linux_backend {
namespace {

bool kernel_passes(const can_filter& filter, canid_t wire_id) {
  return (wire_id & filter.can_mask) == (filter.can_id & filter.can_mask);
}

canid_t wire_id(std::uint32_t id, bool extended, bool remote = false) {
  CanFrame frame;
  frame.id = id;
  frame.extended = extended;
  frame.remote = remote;
  can_frame out{};
  EXPECT_TRUE(encode_can_frame(frame, out));
  return out.can_id;
}

TEST(LinuxCanCodec, ExtendedDataFrameRoundTrips) {
  CanFrame frame;
  frame.id = 0x1ABCDEF0 & CAN_EFF_MASK;
  frame.extended = true;
  frame.dlc = 5;
  frame.data = {1, 2, 3, 4, 5, 0xEE, 0xEE, 0xEE};
  can_frame wire{};
  ASSERT_TRUE(encode_can_frame(frame, wire));
  EXPECT_EQ(wire.can_id, frame.id | CAN_EFF_FLAG);
  EXPECT_EQ(wire.len, 5);
  EXPECT_EQ(wire.data[4], 5);
  EXPECT_EQ(wire.data[5], 0) << "bytes past the dlc are not sent";

  CanFrame back;
  decode_can_frame(wire, back);
  EXPECT_EQ(back.id, frame.id);
  EXPECT_TRUE(back.extended);
  EXPECT_FALSE(back.remote);
  EXPECT_EQ(back.dlc, 5);
  EXPECT_EQ(back.data[4], 5);
  EXPECT_EQ(back.data[5], 0);
}

TEST(LinuxCanCodec, StandardRemoteFrameCarriesLengthButNoData) {
  CanFrame frame;
  frame.id = 0x123;
  frame.extended = false;
  frame.remote = true;
  frame.dlc = 8;
  frame.data = {9, 9, 9, 9, 9, 9, 9, 9};
  can_frame wire{};
  ASSERT_TRUE(encode_can_frame(frame, wire));
  EXPECT_EQ(wire.can_id, 0x123u | CAN_RTR_FLAG);
  EXPECT_EQ(wire.len, 8);
  EXPECT_EQ(wire.data[0], 0);

  CanFrame back;
  decode_can_frame(wire, back);
  EXPECT_EQ(back.id, 0x123u);
  EXPECT_FALSE(back.extended);
  EXPECT_TRUE(back.remote);
  EXPECT_EQ(back.dlc, 8);
  EXPECT_EQ(back.data[0], 0);
}

TEST(LinuxCanCodec, RejectsIdsTooWideAndDlcAboveEight) {
  can_frame wire{};
  CanFrame standard;
  standard.extended = false;
  standard.id = 0x800;  // 12 bits
  EXPECT_FALSE(encode_can_frame(standard, wire));
  CanFrame extended;
  extended.extended = true;
  extended.id = 0x20000000;  // 30 bits
  EXPECT_FALSE(encode_can_frame(extended, wire));
  CanFrame long_frame;
  long_frame.dlc = 9;
  EXPECT_FALSE(encode_can_frame(long_frame, wire));
}

TEST(LinuxCanCodec, DecodeCutsAnOversizedLength) {
  can_frame wire{};
  wire.can_id = 0x10 | CAN_EFF_FLAG;
  wire.len = 15;
  CanFrame back;
  decode_can_frame(wire, back);
  EXPECT_EQ(back.dlc, 8);
}

TEST(LinuxCanCodec, FilterMatchesMaskedIdOfTheSameWidthOnly) {
  // DroneCAN-style: match a 29-bit id on its low byte (the source node id).
  const can_filter node_42 = encode_can_filter(CanFilter{0x2A, 0xFF, true});
  EXPECT_TRUE(kernel_passes(node_42, wire_id(0x1234562A, true)));
  EXPECT_TRUE(kernel_passes(node_42, wire_id(0x0000002A, true)));
  EXPECT_FALSE(kernel_passes(node_42, wire_id(0x1234562B, true)));
  EXPECT_FALSE(kernel_passes(node_42, wire_id(0x02A, false))) << "an 11-bit frame must not pass a 29-bit filter";
  EXPECT_TRUE(kernel_passes(node_42, wire_id(0x1234562A, true, /*remote=*/true))) << "RTR is not filtered on";

  const can_filter standard = encode_can_filter(CanFilter{0x123, 0x7FF, false});
  EXPECT_TRUE(kernel_passes(standard, wire_id(0x123, false)));
  EXPECT_FALSE(kernel_passes(standard, wire_id(0x123, true))) << "a 29-bit frame must not pass an 11-bit filter";
  EXPECT_FALSE(kernel_passes(standard, wire_id(0x124, false)));
}

TEST(LinuxCanCodec, ZeroMaskPassesEveryFrameOfItsWidth) {
  const can_filter any_extended = encode_can_filter(CanFilter{0, 0, true});
  EXPECT_TRUE(kernel_passes(any_extended, wire_id(0x1FFFFFFF, true)));
  EXPECT_TRUE(kernel_passes(any_extended, wire_id(0, true)));
  EXPECT_FALSE(kernel_passes(any_extended, wire_id(0x7FF, false)));
}

}  // namespace
}  // namespace strata::hal::linux_backend
