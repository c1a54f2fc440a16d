// float16 <-> float: exact values, rounding, subnormals, infinities, NaN, and a full round trip.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "strata/drivers/gimbal/float16.hpp"

namespace strata::drivers::gimbal {
namespace {

TEST(Float16, KnownValues) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0f), 0xC000);
  EXPECT_EQ(float_to_half(0.5f), 0x3800);
  EXPECT_EQ(float_to_half(65504.0f), 0x7BFF);  // largest finite
  EXPECT_EQ(float_to_half(0.70710678f), 0x39A8);
  EXPECT_EQ(half_to_float(0x3C00), 1.0f);
  EXPECT_EQ(half_to_float(0x7BFF), 65504.0f);
  EXPECT_EQ(half_to_float(0xC000), -2.0f);
  EXPECT_TRUE(std::signbit(half_to_float(0x8000)));
}

TEST(Float16, RoundsToNearestEven) {
  // Between 1 and the next half (1 + 2^-10): the midpoint goes to even (1), above it goes up.
  EXPECT_EQ(float_to_half(1.0f + 0x1.0p-11f), 0x3C00);
  EXPECT_EQ(float_to_half(1.0f + 0x1.0p-11f + 0x1.0p-20f), 0x3C01);
  EXPECT_EQ(float_to_half(1.0f + 3 * 0x1.0p-11f), 0x3C02);  // midpoint of 0x3C01/0x3C02: even is 0x3C02
  EXPECT_EQ(float_to_half(2047.0f / 1024.0f * 1.0f + 0x1.0p-11f), 0x4000);  // carry into the exponent
}

TEST(Float16, InfinityAndOverflow) {
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_EQ(float_to_half(65519.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00);  // rounds up to infinity
  EXPECT_EQ(float_to_half(1e10f), 0x7C00);
  EXPECT_TRUE(std::isinf(half_to_float(0x7C00)));
  EXPECT_TRUE(std::isinf(half_to_float(0xFC00)) && half_to_float(0xFC00) < 0);
}

TEST(Float16, NaNStaysNaN) {
  const std::uint16_t h = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(h & 0x7C00, 0x7C00);
  EXPECT_NE(h & 0x3FF, 0);
  EXPECT_TRUE(std::isnan(half_to_float(0x7E00)));
  EXPECT_TRUE(std::isnan(half_to_float(0x7C01)));  // signalling payload is still NaN
  const float signalling = std::bit_cast<float>(0x7F800001u);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(signalling))));
}

TEST(Float16, Subnormals) {
  EXPECT_EQ(half_to_float(0x0001), 0x1.0p-24f);  // smallest subnormal
  EXPECT_EQ(half_to_float(0x03FF), 1023 * 0x1.0p-24f);
  EXPECT_EQ(half_to_float(0x0400), 0x1.0p-14f);  // smallest normal
  EXPECT_EQ(float_to_half(0x1.0p-24f), 0x0001);
  EXPECT_EQ(float_to_half(1023 * 0x1.0p-24f), 0x03FF);
  EXPECT_EQ(float_to_half(0x1.0p-25f), 0x0000);               // midpoint to even: zero
  EXPECT_EQ(float_to_half(0x1.8p-25f), 0x0001);               // above the midpoint
  EXPECT_EQ(float_to_half(3 * 0x1.0p-25f), 0x0002);           // 1.5 units: to even (2)
  EXPECT_EQ(float_to_half(0x1.0p-30f), 0x0000);
  EXPECT_EQ(float_to_half(-0x1.0p-24f), 0x8001);
  EXPECT_EQ(float_to_half(1023.5f * 0x1.0p-24f), 0x0400);     // rounds up into the normals
}

TEST(Float16, EveryHalfRoundTrips) {
  for (unsigned h = 0; h <= 0xFFFF; ++h) {
    const auto half = static_cast<std::uint16_t>(h);
    const float f = half_to_float(half);
    if (std::isnan(f)) {
      EXPECT_TRUE(std::isnan(half_to_float(float_to_half(f))));
      continue;
    }
    ASSERT_EQ(float_to_half(f), half) << "half 0x" << std::hex << h;
  }
}

}  // namespace
}  // namespace strata::drivers::gimbal
