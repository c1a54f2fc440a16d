// The D435i drivers' consumer side on another thread: samples and frames cross the SPSC queues, frame
// buffers return to the pool from the consumer, and stats() is read concurrently (run under TSan in CI).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "strata/drivers/d435i/depth_stream.hpp"
#include "strata/drivers/d435i/imu_driver.hpp"
#include "strata/hal/soft/soft_hid_device.hpp"
#include "strata/hal/soft/soft_usb_device.hpp"
#include "strata/sim/d435i_emulator.hpp"

namespace strata {
namespace {

using namespace core::literals;

TEST(D435iConcurrency, ConsumersOnAnotherThreadSeeEverySampleAndFrame) {
  core::SimulatedClock clock;
  sim::D435iEmulatorConfig config;
  config.width = 64;
  config.height = 48;
  sim::D435iEmulator emulator(config);
  hal::soft::SoftHidDevice hid("soft:imu", clock, emulator);
  hal::soft::SoftUsbDevice usb("soft:depth", clock, emulator);
  auto imu = std::make_unique<drivers::d435i::D435iImuDriver>("imu", hid, clock);
  drivers::d435i::DepthStreamConfig dcfg;
  dcfg.width = config.width;
  dcfg.height = config.height;
  dcfg.endpoint = sim::D435iEmulator::kDepthEndpoint;
  core::BufferPool pool;
  ASSERT_TRUE(pool.init(4, dcfg.frame_bytes(), "depth").ok());
  drivers::d435i::D435iDepthDriver depth("depth", usb, pool, dcfg);

  std::atomic<bool> done{false};
  std::uint64_t popped_samples = 0, popped_frames = 0, stat_reads = 0;
  std::thread consumer([&] {
    drivers::d435i::ImuSample s;
    drivers::d435i::DepthFrame f;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (imu->samples().try_pop(s)) ++popped_samples;
      while (depth.frames().try_pop(f)) {
        EXPECT_TRUE(pool.release(f.buffer));
        ++popped_frames;
      }
      stat_reads += imu->stats().accel_samples > 0 ? 1 : 0;
      stat_reads += depth.stats().frames > 0 ? 1 : 0;
      if (finished) break;
      std::this_thread::yield();
    }
  });
  for (int i = 0; i < 1000; ++i) {  // 5 s of virtual time
    clock.advance_to(clock.now() + 5_ms);
    imu->step(clock.now());
    depth.step(clock.now());
    if (i % 50 == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  const auto is = imu->stats();
  const auto ds = depth.stats();
  EXPECT_NEAR(static_cast<double>(is.accel_samples + is.gyro_samples + is.queue_drops), 650.0 * 5, 5);
  EXPECT_EQ(popped_samples, is.accel_samples + is.gyro_samples);
  EXPECT_EQ(popped_frames, ds.frames);
  // A slow consumer can hold all four buffers: such frames are counted as pool_exhausted, never lost silently.
  EXPECT_NEAR(static_cast<double>(ds.frames + ds.pool_exhausted + ds.queue_drops), 150.0, 2);
  EXPECT_GT(popped_frames, 0u);
  EXPECT_EQ(pool.in_use(), 0u);
  EXPECT_GT(stat_reads, 0u);
}

}  // namespace
}  // namespace strata
