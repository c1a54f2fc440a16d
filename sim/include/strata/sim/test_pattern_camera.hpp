#pragma once
// A camera emulator that renders a test pattern until the simulated worlds can be rendered: a
// checkerboard that scrolls one square per second over a horizontal gradient, with the frame's
// sequence number written in binary in the top-left corner so that a consumer can check which frame
// it holds. Packed RGB (RGB3) or 8-bit grey (GREY).
#include <cstdint>

#include "strata/hal/soft/soft_video_source.hpp"

namespace strata::sim {

class TestPatternCamera final : public hal::soft::VideoEmulator {
 public:
  explicit TestPatternCamera(hal::VideoFormat format) : format_(format) {}
  hal::VideoFormat format() const override { return format_; }
  void render(std::span<std::byte> pixels, core::Timestamp capture_time, std::uint64_t sequence) override;

  // The sequence number the pattern carries, read back from rendered pixels (for tests and consumers).
  static std::uint64_t read_sequence(std::span<const std::byte> pixels, const hal::VideoFormat& format);

 private:
  hal::VideoFormat format_;
};

}  // namespace strata::sim
