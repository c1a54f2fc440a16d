// Gimbal message layouts: Status with and without the covariance tail, AngularCommand, NodeStatus.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "strata/drivers/gimbal/float16.hpp"
#include "strata/drivers/gimbal/gimbal_messages.hpp"

namespace strata::drivers::gimbal {
namespace {

std::vector<std::uint8_t> status_payload(std::size_t covariance_entries) {
  std::vector<std::uint8_t> p{3, 1};
  for (const float v : {0.0f, -0.70710678f, 0.0f, 0.70710678f}) {
    const std::uint16_t h = float_to_half(v);
    p.push_back(static_cast<std::uint8_t>(h & 0xFF));
    p.push_back(static_cast<std::uint8_t>(h >> 8));
  }
  for (std::size_t i = 0; i < covariance_entries; ++i) {
    const std::uint16_t h = i == 2 ? 0x7C00 : float_to_half(0.001f * static_cast<float>(i + 1));  // entry 2: +inf
    p.push_back(static_cast<std::uint8_t>(h & 0xFF));
    p.push_back(static_cast<std::uint8_t>(h >> 8));
  }
  return p;
}

TEST(GimbalStatus, DecodesTheCovarianceTailFromThePayloadLength) {
  for (const std::size_t n : {0u, 1u, 3u, 9u}) {
    const auto p = status_payload(n);
    const auto s = decode_status(p);
    ASSERT_TRUE(s.ok()) << n;
    EXPECT_EQ(s.value().gimbal_id, 3);
    EXPECT_EQ(s.value().mode, GimbalMode::orientation_fixed_frame);
    EXPECT_NEAR(s.value().camera_orientation_in_body.y, -0.7071f, 1e-3f);
    ASSERT_EQ(s.value().covariance.size(), n);
    if (n >= 1) {
      EXPECT_NEAR(s.value().covariance[0], 0.001f, 1e-6f);
    }
    if (n >= 3) {
      EXPECT_TRUE(std::isinf(s.value().covariance[2]));
    }
  }
}

TEST(GimbalStatus, RefusesBadLengthsAndModes) {
  auto p = status_payload(0);
  EXPECT_FALSE(decode_status(std::span<const std::uint8_t>(p.data(), 9)).ok());
  p.push_back(0);  // half a float16
  EXPECT_FALSE(decode_status(p).ok());
  auto big = status_payload(10);
  EXPECT_FALSE(decode_status(big).ok());
  auto bad_mode = status_payload(0);
  bad_mode[1] = 4;
  EXPECT_FALSE(decode_status(bad_mode).ok());
}

TEST(AngularCommand, Layout) {
  AngularCommand c;
  c.gimbal_id = 7;
  c.mode = GimbalMode::orientation_fixed_frame;
  c.quaternion = {0.0f, -0.70710678f, 0.0f, 0.70710678f};
  std::array<std::uint8_t, kAngularCommandBytes> p;
  encode_angular_command(c, p);
  EXPECT_EQ(p, (std::array<std::uint8_t, 10>{7, 1, 0x00, 0x00, 0xa8, 0xb9, 0x00, 0x00, 0xa8, 0x39}));
}

TEST(NodeStatus, RoundTripsWithBitFieldsFromTheTop) {
  NodeStatus n;
  n.uptime_sec = 0x01020304;
  n.health = NodeHealth::error;
  n.mode = static_cast<std::uint8_t>(NodeMode::maintenance);
  n.sub_mode = 5;
  n.vendor_specific_status_code = 0xBEEF;
  std::array<std::uint8_t, kNodeStatusBytes> p;
  encode_node_status(n, p);
  EXPECT_EQ(p, (std::array<std::uint8_t, 7>{0x04, 0x03, 0x02, 0x01, (2 << 6) | (2 << 3) | 5, 0xEF, 0xBE}));
  const auto d = decode_node_status(p);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value().uptime_sec, 0x01020304u);
  EXPECT_EQ(d.value().health, NodeHealth::error);
  EXPECT_EQ(d.value().mode, 2);
  EXPECT_EQ(d.value().sub_mode, 5);
  EXPECT_EQ(d.value().vendor_specific_status_code, 0xBEEF);
  EXPECT_FALSE(decode_node_status(std::span<const std::uint8_t>(p.data(), 6)).ok());
}

}  // namespace
}  // namespace strata::drivers::gimbal
