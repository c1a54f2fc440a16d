// Packing V4L2 buffers (rows bytes_per_line apart) into pool buffers, and the 64-bit sequence.
#include "strata/hal/linux/v4l2_frame_copy.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace strata::hal::linux_backend {
namespace {

VideoFormat grey(std::uint32_t width, std::uint32_t height) {
  return VideoFormat{width, height, fourcc('G', 'R', 'E', 'Y'), 30};
}

// A driver buffer whose pixel (x, y) holds y * 16 + x and whose padding holds 0xEE.
std::vector<std::byte> padded_source(std::size_t width, std::size_t height, std::size_t bytes_per_line) {
  std::vector<std::byte> source(bytes_per_line * height, std::byte{0xEE});
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) source[y * bytes_per_line + x] = static_cast<std::byte>(y * 16 + x);
  }
  return source;
}

TEST(LinuxFrameCopy, UnpaddedFrameIsCopiedWhole) {
  const VideoFormat format{4, 2, fourcc('Y', 'U', 'Y', 'V'), 30};  // 8 bytes per row
  std::vector<std::byte> source(16);
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = static_cast<std::byte>(i);
  std::vector<std::byte> destination(32, std::byte{0});
  EXPECT_EQ(copy_packed_frame(source, 8, format, destination), 16u);
  EXPECT_EQ(destination[15], std::byte{15});
  EXPECT_EQ(destination[16], std::byte{0});
}

TEST(LinuxFrameCopy, RowPaddingIsRemoved) {
  const VideoFormat format = grey(3, 4);
  const auto source = padded_source(3, 4, 8);
  std::vector<std::byte> destination(format.frame_bytes());
  ASSERT_EQ(copy_packed_frame(source, 8, format, destination), 12u);
  for (std::size_t y = 0; y < 4; ++y) {
    for (std::size_t x = 0; x < 3; ++x) EXPECT_EQ(destination[y * 3 + x], static_cast<std::byte>(y * 16 + x));
  }
}

TEST(LinuxFrameCopy, LastRowWithoutItsPaddingStillCounts) {
  const VideoFormat format = grey(3, 2);
  auto source = padded_source(3, 2, 8);
  source.resize(8 + 3);  // the driver left out the final padding
  std::vector<std::byte> destination(format.frame_bytes());
  EXPECT_EQ(copy_packed_frame(source, 8, format, destination), 6u);
  EXPECT_EQ(destination[5], std::byte{0x12});
}

TEST(LinuxFrameCopy, ShortDriverBufferGivesAShortFrame) {
  const VideoFormat format = grey(3, 4);
  auto source = padded_source(3, 4, 8);
  source.resize(8 * 2);
  std::vector<std::byte> destination(format.frame_bytes());
  EXPECT_EQ(copy_packed_frame(source, 8, format, destination), 6u);
}

TEST(LinuxFrameCopy, NeverWritesPastTheDestination) {
  const VideoFormat format = grey(3, 4);
  const auto source = padded_source(3, 4, 8);
  std::vector<std::byte> destination(7, std::byte{0});
  EXPECT_EQ(copy_packed_frame(source, 8, format, std::span<std::byte>(destination).first(7)), 6u);
  EXPECT_EQ(destination[6], std::byte{0});
  EXPECT_EQ(copy_packed_frame(std::span<const std::byte>(source).first(5), 3, format, destination), 5u);
}

TEST(LinuxFrameSequence, ExtendsAcrossTheThirtyTwoBitWrap) {
  FrameSequence sequence;
  EXPECT_EQ(sequence.extend(0xFFFFFFFEu), 0xFFFFFFFEu);
  EXPECT_EQ(sequence.extend(0xFFFFFFFFu), 0xFFFFFFFFu);
  EXPECT_EQ(sequence.extend(0u), 0x100000000u);
  EXPECT_EQ(sequence.extend(2u), 0x100000002u) << "a gap stays a gap";
}

}  // namespace
}  // namespace strata::hal::linux_backend
