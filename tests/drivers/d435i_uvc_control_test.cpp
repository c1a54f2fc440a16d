// D435i control plane: UVC stream-control block and HW-monitor command/answer formats.
#include <gtest/gtest.h>

#include <array>

#include "strata/drivers/d435i/uvc_control.hpp"

namespace strata::drivers::d435i {
namespace {

TEST(D435iHwm, CommandLayout) {
  const std::uint8_t payload[3] = {0xAA, 0xBB, 0xCC};
  HwmCommand cmd;
  cmd.opcode = 0x15;  // GETINTCAL
  cmd.param[0] = 25;
  cmd.param[3] = 0x01020304;
  cmd.data = payload;
  std::array<std::uint8_t, kHwmBufferBytes> buf;
  const auto n = build_hwm_command(cmd, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 27u);
  EXPECT_EQ(buf[0], 23);  // total − 4
  EXPECT_EQ(buf[1], 0);
  EXPECT_EQ(buf[2], 0xAB);
  EXPECT_EQ(buf[3], 0xCD);
  EXPECT_EQ(buf[4], 0x15);
  EXPECT_EQ(buf[8], 25);
  EXPECT_EQ(buf[20], 0x04);
  EXPECT_EQ(buf[23], 0x01);
  EXPECT_EQ(buf[24], 0xAA);
  EXPECT_EQ(buf[26], 0xCC);
  EXPECT_EQ(buf[27], 0);
  std::array<std::uint8_t, 1001> big{};
  cmd.data = big;
  EXPECT_FALSE(build_hwm_command(cmd, buf).ok());
}

TEST(D435iHwm, AnswerEchoAndErrors) {
  const std::uint8_t ok[] = {0x10, 0, 0, 0, 7, 8};
  const auto r = parse_hwm_response(0x10, ok);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.value().size(), 2u);
  EXPECT_EQ(r.value()[0], 7);
  EXPECT_EQ(parse_hwm_response(0x15, ok).error().code(), core::ErrorCode::corrupt_data);
  const std::uint8_t err[] = {0xFE, 0xFF, 0xFF, 0xFF};  // −2
  const auto e = parse_hwm_response(0x10, err);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code(), core::ErrorCode::io_error);
  EXPECT_EQ(e.error().sys_errno(), -2);
  const std::uint8_t tiny[] = {0x10, 0};
  EXPECT_FALSE(parse_hwm_response(0x10, tiny).ok());
}

TEST(D435iHwm, GvdFields) {
  std::array<std::uint8_t, 256> g{};
  g[12] = 5;
  g[13] = 12;
  g[124] = 0xFA;
  g[178] = 1;
  const auto info = parse_gvd(g);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.value().fw_version[0], 5);
  EXPECT_EQ(info.value().fw_version[1], 12);
  EXPECT_EQ(info.value().imu_acc_chip_id, 0xFA);
  EXPECT_TRUE(info.value().imu_present);
  EXPECT_FALSE(parse_gvd(std::span<const std::uint8_t>(g.data(), 100)).ok());
}

TEST(D435iStreamControl, RoundTripAndUvc10Length) {
  StreamControl c;
  c.format_index = 2;
  c.frame_index = 5;
  c.frame_interval_100ns = 333333;
  c.max_video_frame_size = 640 * 480 * 2;
  c.max_payload_transfer_size = 0x12345678;
  c.clock_frequency = 1'000'000;
  c.max_version = 3;
  std::array<std::uint8_t, kStreamControlBytes> b{};
  encode_stream_control(c, b);
  EXPECT_EQ(b[2], 2);
  EXPECT_EQ(b[3], 5);
  EXPECT_EQ(b[4], 0x15);  // 333333 = 0x00051615
  EXPECT_EQ(b[22], 0x78);
  const auto p = parse_stream_control(b);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value().max_video_frame_size, 614400u);
  EXPECT_EQ(p.value().clock_frequency, 1'000'000u);
  EXPECT_EQ(p.value().max_version, 3);
  const auto old = parse_stream_control(std::span<const std::uint8_t>(b.data(), 26));
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(old.value().clock_frequency, 0u);
  EXPECT_FALSE(parse_stream_control(std::span<const std::uint8_t>(b.data(), 25)).ok());
}

}  // namespace
}  // namespace strata::drivers::d435i
