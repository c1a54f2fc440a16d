#include "strata/hal/soft/soft_video_source.hpp"

#include <gtest/gtest.h>

namespace strata::hal::soft {
namespace {

using namespace core::literals;

class GradientCamera final : public VideoEmulator {
 public:
  VideoFormat format() const override { return VideoFormat{64, 48, fourcc('G', 'R', 'E', 'Y'), 30}; }
  void render(std::span<std::byte> pixels, core::Timestamp, std::uint64_t sequence) override {
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = std::byte(static_cast<std::uint8_t>(i + sequence));
  }
};

TEST(SoftVideoSource, FramesAtTheirRateWithCaptureTimes) {
  core::SimulatedClock clock;
  GradientCamera cam;
  SoftVideoSource video("soft:video0", clock, cam, 10_ms);
  core::BufferPool pool;
  ASSERT_TRUE(pool.init(4, cam.format().frame_bytes(), "frames").ok());
  int frames = 0;
  for (int ms = 1; ms <= 1000; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    VideoFrame f;
    if (!video.grab(f, pool, 0_ms).value()) continue;
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(frames));
    EXPECT_EQ(f.capture_time.ns, static_cast<std::int64_t>(f.sequence) * 1'000'000'000LL / 30);
    EXPECT_GE(clock.now() - f.capture_time, 10_ms);
    EXPECT_EQ(pool.data(f.buffer)[1], std::byte(static_cast<std::uint8_t>(1 + f.sequence)));
    EXPECT_TRUE(pool.release(f.buffer));
    ++frames;
  }
  EXPECT_EQ(frames, 30);  // captures at 0..966 ms, all available within the second
  EXPECT_EQ(video.dropped_frames(), 0u);
}

TEST(SoftVideoSource, SlowConsumerGetsNewestAndDropsAreCounted) {
  core::SimulatedClock clock;
  GradientCamera cam;
  SoftVideoSource video("soft:video0", clock, cam, 0_ms);
  core::BufferPool pool;
  ASSERT_TRUE(pool.init(2, cam.format().frame_bytes(), "frames").ok());
  clock.advance_to(core::Timestamp{} + 500_ms);
  VideoFrame f;
  ASSERT_TRUE(video.grab(f, pool, 0_ms).value());
  EXPECT_EQ(f.sequence, 15u);  // 500 ms at 30 fps: frame 15 captured at 500 ms
  EXPECT_EQ(video.dropped_frames(), 15u);
  ASSERT_TRUE(pool.release(f.buffer));
}

}  // namespace
}  // namespace strata::hal::soft
