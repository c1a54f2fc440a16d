#include "strata/sim/test_pattern_camera.hpp"

namespace strata::sim {

namespace {
constexpr std::uint32_t kSquarePixels = 64;
constexpr std::uint32_t kBitPixels = 8;  // each sequence bit is an 8x8 block, 32 bits in a row
constexpr int kSequenceBits = 32;

std::size_t bytes_per_pixel(const hal::VideoFormat& f) { return f.pixel_format == hal::fourcc('G', 'R', 'E', 'Y') ? 1 : 3; }
}  // namespace

void TestPatternCamera::render(std::span<std::byte> pixels, core::Timestamp capture_time, std::uint64_t sequence) {
  const std::size_t bpp = bytes_per_pixel(format_);
  const auto shift = static_cast<std::uint32_t>((capture_time.ns / 1'000'000) * kSquarePixels / 1000);
  for (std::uint32_t y = 0; y < format_.height; ++y) {
    std::byte* row = pixels.data() + static_cast<std::size_t>(y) * format_.width * bpp;
    for (std::uint32_t x = 0; x < format_.width; ++x) {
      std::uint8_t value;
      if (y < kBitPixels && x < kBitPixels * kSequenceBits) {
        value = ((sequence >> (x / kBitPixels)) & 1u) != 0 ? 255 : 0;
      } else {
        const bool dark = (((x + shift) / kSquarePixels) + (y / kSquarePixels)) % 2 == 0;
        const auto gradient = static_cast<std::uint8_t>(x * 127 / (format_.width == 0 ? 1 : format_.width));
        value = static_cast<std::uint8_t>(dark ? gradient / 2 : 128 + gradient);
      }
      for (std::size_t c = 0; c < bpp; ++c) row[x * bpp + c] = std::byte(value);
    }
  }
}

std::uint64_t TestPatternCamera::read_sequence(std::span<const std::byte> pixels, const hal::VideoFormat& format) {
  const std::size_t bpp = bytes_per_pixel(format);
  std::uint64_t sequence = 0;
  for (int bit = 0; bit < kSequenceBits; ++bit) {
    const std::size_t x = static_cast<std::size_t>(bit) * kBitPixels + kBitPixels / 2;
    const std::size_t offset = (static_cast<std::size_t>(kBitPixels / 2) * format.width + x) * bpp;
    if (offset < pixels.size() && std::to_integer<std::uint8_t>(pixels[offset]) > 127) sequence |= std::uint64_t{1} << bit;
  }
  return sequence;
}

}  // namespace strata::sim
