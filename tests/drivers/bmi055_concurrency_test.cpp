// The driver's sample queue and statistics read from another thread while the driver runs (as the
// daemon's ThreadExecutive and health task do); meant for the TSan build.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "strata/drivers/bmi055/driver.hpp"
#include "strata/hal/soft/soft_bus_device.hpp"
#include "strata/hal/soft/soft_gpio_line.hpp"
#include "strata/sim/bmi055_emulator.hpp"

namespace strata::drivers::bmi055 {
namespace {

using namespace core::literals;

TEST(Bmi055DriverThreads, QueueAndStatsAreSafeFromAnotherThread) {
  core::SimulatedClock clock;
  sim::Bmi055Emulator emu;
  hal::soft::SoftSpiDevice accel("soft:spi0.0", clock, emu.accel_bus());
  hal::soft::SoftSpiDevice gyro("soft:spi0.1", clock, emu.gyro_bus());
  hal::soft::SoftGpioLine drdy("soft:gpiochip0:17", clock, emu.accel_int1(), hal::GpioEdgeKind::rising);
  auto driver = std::make_unique<Bmi055Driver>("imu0", accel, gyro, &drdy, clock);

  std::atomic<bool> done{false};
  std::uint64_t consumed = 0;
  std::uint64_t last_seen_published = 0;
  std::thread consumer([&] {
    ImuSample s;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (driver->samples().try_pop(s)) ++consumed;
      const Bmi055Stats st = driver->stats();
      last_seen_published = st.accel_samples + st.gyro_samples;
      if (finished) return;
      std::this_thread::yield();
    }
  });
  for (int i = 0; i < 3000; ++i) {
    clock.advance_to(clock.now() + 1_ms);
    driver->step(clock.now());
    // Virtual time runs far ahead of the consumer thread: wait for it rather than fill the queue.
    while (driver->samples().size_approx() > Bmi055Driver::kQueueCapacity / 2) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  const Bmi055Stats st = driver->stats();
  EXPECT_EQ(last_seen_published, st.accel_samples + st.gyro_samples);
  EXPECT_EQ(consumed, st.accel_samples + st.gyro_samples);  // everything published was consumed
  EXPECT_GT(consumed, 11'000u);
  EXPECT_EQ(st.queue_drops, 0u);
}

}  // namespace
}  // namespace strata::drivers::bmi055
