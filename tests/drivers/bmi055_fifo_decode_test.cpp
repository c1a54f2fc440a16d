#include "strata/drivers/bmi055/fifo_decode.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>

namespace strata::drivers::bmi055 {
namespace {

constexpr double kDps = kPi / 180.0;

RawTriplet accel(std::array<std::uint8_t, 6> bytes) { return decode_accel_frame(bytes); }
RawTriplet gyro(std::array<std::uint8_t, 6> bytes) { return decode_gyro_frame(bytes); }

TEST(Bmi055FifoDecode, AccelTwelveBitLeftJustified) {
  // +1, -1, 0: LSB byte holds data[3:0] in bits 7..4; MSB byte holds data[11:4].
  RawTriplet r = accel({0x10, 0x00, 0xF0, 0xFF, 0x00, 0x00});
  EXPECT_EQ(r.x, 1);
  EXPECT_EQ(r.y, -1);
  EXPECT_EQ(r.z, 0);
  // Full scale both ways, and a value spread over both bytes (0x5A3 = 1443; 0xA5D = -1443).
  r = accel({0xF0, 0x7F, 0x00, 0x80, 0x30, 0x5A});
  EXPECT_EQ(r.x, 2047);
  EXPECT_EQ(r.y, -2048);
  EXPECT_EQ(r.z, 0x5A3);
  r = accel({0xD0, 0xA5, 0x00, 0x00, 0x00, 0x00});
  EXPECT_EQ(r.x, -1443);
}

TEST(Bmi055FifoDecode, AccelIgnoresTheLowNibble) {
  // bit0 is new_data in the data registers; bits 3..1 are unused.
  const RawTriplet r = accel({0x1F, 0x00, 0xF1, 0xFF, 0x0E, 0x00});
  EXPECT_EQ(r.x, 1);
  EXPECT_EQ(r.y, -1);
  EXPECT_EQ(r.z, 0);
}

TEST(Bmi055FifoDecode, AccelScaleAtSixteenG) {
  // ±16 g is 128 LSB/g: 128 counts (word 0x0800) are one standard gravity.
  const double k = accel_mps2_per_lsb(0x0C);
  EXPECT_DOUBLE_EQ(k, kStandardGravity_mps2 / 128.0);
  const DecodedFrame f = scale_accel(accel({0x00, 0x08, 0x00, 0xF8, 0x00, 0x00}), k);
  EXPECT_DOUBLE_EQ(f.value.x, kStandardGravity_mps2);
  EXPECT_DOUBLE_EQ(f.value.y, -kStandardGravity_mps2);
  EXPECT_DOUBLE_EQ(f.value.z, 0.0);
  EXPECT_FALSE(f.saturated);
  EXPECT_DOUBLE_EQ(accel_mps2_per_lsb(0x03), kStandardGravity_mps2 / 1024.0);
  EXPECT_DOUBLE_EQ(accel_mps2_per_lsb(0x05), kStandardGravity_mps2 / 512.0);
  EXPECT_DOUBLE_EQ(accel_mps2_per_lsb(0x08), kStandardGravity_mps2 / 256.0);
  EXPECT_EQ(accel_mps2_per_lsb(0x00), 0.0);  // undefined code: no scale, not a guess
}

TEST(Bmi055FifoDecode, AccelFullScaleIsSymmetricAndFlagged) {
  const double k = accel_mps2_per_lsb(0x0C);
  const DecodedFrame f = scale_accel(accel({0x00, 0x80, 0xF0, 0x7F, 0x00, 0x00}), k);
  EXPECT_DOUBLE_EQ(f.value.x, -2047 * k);
  EXPECT_DOUBLE_EQ(f.value.y, 2047 * k);
  EXPECT_TRUE(f.saturated);
}

TEST(Bmi055FifoDecode, GyroSixteenBitAndScale) {
  // 164 counts = 10 °/s at ±2000 °/s (16.4 LSB per °/s); -164 = 0xFF5C.
  const RawTriplet r = gyro({0xA4, 0x00, 0x5C, 0xFF, 0x01, 0x00});
  EXPECT_EQ(r.x, 164);
  EXPECT_EQ(r.y, -164);
  EXPECT_EQ(r.z, 1);
  const double k = gyro_radps_per_lsb(0x00);
  EXPECT_NEAR(k, 1065e-6, 1e-6);  // Linux bmg160 table: 1065 µrad/s (from the rounded 61 m°/s)
  const DecodedFrame f = scale_gyro(r, k);
  EXPECT_NEAR(f.value.x, 10.0 * kDps, 1e-12);
  EXPECT_NEAR(f.value.y, -10.0 * kDps, 1e-12);
  EXPECT_NEAR(gyro_radps_per_lsb(0x04), kDps / 262.4, 1e-15);
  EXPECT_EQ(gyro_radps_per_lsb(0x05), 0.0);
}

TEST(Bmi055FifoDecode, GyroInt16MinIsNegativeFullScaleWithoutOverflow) {
  const RawTriplet r = gyro({0x00, 0x80, 0xFF, 0x7F, 0x00, 0x00});
  EXPECT_EQ(r.x, std::numeric_limits<std::int16_t>::min());
  EXPECT_EQ(r.y, std::numeric_limits<std::int16_t>::max());
  EXPECT_FALSE(is_empty_gyro_frame(r));  // one axis at INT16_MIN is data
  const double k = gyro_radps_per_lsb(0x00);
  const DecodedFrame f = scale_gyro(r, k);
  EXPECT_DOUBLE_EQ(f.value.x, -32767 * k);  // negating it stays in range
  EXPECT_DOUBLE_EQ(-f.value.x, f.value.y);
  EXPECT_TRUE(f.saturated);
}

TEST(Bmi055FifoDecode, EmptyGyroFramesAreSkippedAndCounted) {
  const std::array<std::uint8_t, 18> bytes{0x00, 0x80, 0x00, 0x80, 0x00, 0x80,   // empty FIFO read
                                           0x0A, 0x00, 0xF6, 0xFF, 0x00, 0x00,   // 10, -10, 0
                                           0x00, 0x80, 0x00, 0x80, 0x00, 0x80};
  std::array<DecodedFrame, 4> out{};
  std::size_t empty = 0;
  const std::size_t n = decode_gyro_fifo(bytes, 1.0, out, empty);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(empty, 2u);
  EXPECT_DOUBLE_EQ(out[0].value.x, 10.0);
  EXPECT_DOUBLE_EQ(out[0].value.y, -10.0);
}

TEST(Bmi055FifoDecode, AccelFifoDecodesWholeFramesOnly) {
  const std::array<std::uint8_t, 13> bytes{0x10, 0x00, 0x20, 0x00, 0x30, 0x00,
                                           0xF0, 0xFF, 0xE0, 0xFF, 0xD0, 0xFF, 0x55};
  std::array<DecodedFrame, 4> out{};
  ASSERT_EQ(decode_accel_fifo(bytes, 1.0, out), 2u);
  EXPECT_DOUBLE_EQ(out[0].value.z, 3.0);
  EXPECT_DOUBLE_EQ(out[1].value.x, -1.0);
  EXPECT_DOUBLE_EQ(out[1].value.z, -3.0);
  std::array<DecodedFrame, 1> small{};
  EXPECT_EQ(decode_accel_fifo(bytes, 1.0, small), 1u);  // never past the output
}

}  // namespace
}  // namespace strata::drivers::bmi055
