// Camera frames paired with the interpolated gimbal attitude: the emulated gimbal on the software CAN
// bus and an emulated camera behind the software video source, in virtual time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "strata/core/alloc_guard.hpp"
#include "strata/drivers/gimbal/camera_frames.hpp"
#include "strata/drivers/gimbal/gimbal_driver.hpp"
#include "strata/hal/soft/soft_can_bus.hpp"
#include "strata/hal/soft/soft_video_source.hpp"
#include "strata/sim/dronecan_gimbal_emulator.hpp"

namespace strata {
namespace {

using namespace core::literals;
using drivers::gimbal::GimbalCameraFrame;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// A small grey camera that writes the frame's sequence number into its first bytes.
class SequenceCamera final : public hal::soft::VideoEmulator {
 public:
  hal::VideoFormat format() const override { return {64, 48, hal::fourcc('G', 'R', 'E', 'Y'), 30}; }
  void render(std::span<std::byte> pixels, core::Timestamp, std::uint64_t sequence) override {
    std::memcpy(pixels.data(), &sequence, sizeof(sequence));
  }
};

struct Rig {
  explicit Rig(hal::soft::FaultPlan can_faults = {})
      : bus("soft:can0", clock, 1000000, can_faults),
        driver("gimbal0", bus, clock),
        video("soft:video0", clock, camera, 40_ms),
        frames("gimbal-camera", video, pool, driver) {
    EXPECT_TRUE(bus.attach(emulator).ok());
    EXPECT_TRUE(driver.start().ok());
    EXPECT_TRUE(pool.init(8, camera.format().frame_bytes(), "gimbal camera").ok());
  }
  template <typename F>
  void run(core::Duration span, F&& on_frame) {
    const core::Timestamp end = clock.now() + span;
    while (clock.now() < end) {
      clock.advance_to(clock.now() + 2_ms);
      driver.step(clock.now());
      frames.step(clock.now());
      GimbalCameraFrame f;
      while (frames.frames().try_pop(f)) {
        on_frame(f);
        EXPECT_TRUE(pool.release(f.frame.buffer));
      }
    }
  }

  core::SimulatedClock clock{core::Timestamp{} + 1_s};
  sim::DroneCanGimbalEmulator emulator;
  hal::soft::SoftCanBus bus;
  drivers::gimbal::GimbalDriver driver;
  SequenceCamera camera;
  hal::soft::SoftVideoSource video;
  core::BufferPool pool;
  drivers::gimbal::GimbalCameraFrames frames;
};

TEST(GimbalCameraFrames, EveryFrameCarriesTheAttitudeAtItsCaptureTime) {
  Rig rig;
  int n = 0;
  double worst_deg = 0;
  std::uint64_t last_sequence = 0;
  rig.run(5_s, [&](const GimbalCameraFrame& f) {
    ++n;
    std::uint64_t sequence = 0;
    std::memcpy(&sequence, rig.pool.data(f.frame.buffer).data(), sizeof(sequence));
    EXPECT_EQ(sequence, f.frame.sequence);
    EXPECT_TRUE(n == 1 || sequence == last_sequence + 1);
    last_sequence = sequence;
    const auto& t = rig.emulator.truth_at(f.frame.capture_time);
    worst_deg = std::max(worst_deg, drivers::gimbal::angle_between({t.x, t.y, t.z, t.w}, f.q_body_camera) * kRadToDeg);
  });
  const auto s = rig.frames.stats();
  RecordProperty("frames", n);
  RecordProperty("worst_deg", std::to_string(worst_deg));
  EXPECT_EQ(s.paired, static_cast<std::uint64_t>(n));
  // 30 fps over 5 s: the last frame is still in transfer (40 ms latency) and the first was captured
  // before any Status.
  EXPECT_GE(n, 147);
  EXPECT_LE(s.without_attitude, 1u);
  EXPECT_EQ(s.queue_drops + s.grab_errors, 0u);
  EXPECT_LT(worst_deg, 0.6);  // includes the 600 deg/s start of the slew to nadir
  EXPECT_EQ(rig.pool.in_use(), 0u);
}

TEST(GimbalCameraFrames, FramesDuringACanOutageAreReleasedAndCounted) {
  hal::soft::FaultPlan faults;
  ASSERT_TRUE(faults.unplugs.push_back({core::Timestamp{} + 3_s, core::Timestamp{} + 4_s}));
  Rig rig(faults);
  int n = 0;
  rig.run(1_s, [&](const GimbalCameraFrame&) {});
  core::ScopedAllocationFreeze freeze;
  rig.run(5_s, [&](const GimbalCameraFrame& f) {
    ++n;
    EXPECT_FALSE(f.frame.capture_time > core::Timestamp{} + 3_s && f.frame.capture_time < core::Timestamp{} + 4_s);
  });
  EXPECT_EQ(freeze.allocations(), 0u);
  const auto s = rig.frames.stats();
  RecordProperty("frames", n);
  RecordProperty("without_attitude", static_cast<int>(s.without_attitude));
  // The 30 frames captured in the outage, and at its edges those whose Status on one side was lost.
  EXPECT_GE(s.without_attitude, 30u);
  EXPECT_LE(s.without_attitude, 34u);
  EXPECT_GE(n, 115);
  EXPECT_GT(rig.driver.stats().send_errors, 0u);  // the bus was down for our commands too
  EXPECT_EQ(rig.pool.in_use(), 0u);
}

}  // namespace
}  // namespace strata
