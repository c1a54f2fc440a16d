// The BMI055 driver against the register-level emulator through the software HAL (SoftSpiDevice ×2,
// SoftGpioLine on the accelerometer's INT1), on a SimulatedClock advanced in 1 ms or 0.5 ms steps.
#include "strata/drivers/bmi055/driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "strata/core/alloc_guard.hpp"
#include "strata/hal/soft/soft_bus_device.hpp"
#include "strata/hal/soft/soft_gpio_line.hpp"
#include "strata/sim/bmi055_emulator.hpp"

namespace strata::drivers::bmi055 {
namespace {

using namespace core::literals;

// What the consumer saw in one window; no allocation while it counts.
struct Tally {
  std::uint64_t accel = 0;
  std::uint64_t gyro = 0;
  Vector3 accel_sum;
  Vector3 gyro_sum;
  double accel_z_sq = 0.0;
  double max_abs_accel = 0.0;
  double temperature_c = std::nan("");
  double gyro_temperature_c = std::nan("");
  core::Timestamp last_accel{-1};
  core::Timestamp last_gyro{-1};
  std::uint64_t non_monotonic = 0;
  std::uint64_t off_grid = 0;  // accel stamps not on the emulator's sampling grid (when checked)
  core::Duration max_gap{};
};

struct Rig {
  explicit Rig(const sim::Bmi055EmulatorConfig& emu_cfg = {}, const hal::soft::FaultPlan& gyro_faults = {})
      : emu(emu_cfg),
        accel_spi("soft:spi0.0", clock, emu.accel_bus()),
        gyro_spi("soft:spi0.1", clock, emu.gyro_bus(), gyro_faults),
        drdy("soft:gpiochip0:17", clock, emu.accel_int1(), hal::GpioEdgeKind::rising),
        driver(std::make_unique<Bmi055Driver>("imu0", accel_spi, gyro_spi, &drdy, clock)) {}

  void run_for(core::Duration d, core::Duration step = 1_ms) {
    const core::Timestamp end = clock.now() + d;
    while (clock.now() < end) {
      clock.advance_to(clock.now() + step);
      driver->step(clock.now());
      drain();
    }
  }
  void drain() {
    ImuSample s;
    while (driver->samples().try_pop(s)) {
      const bool accel = s.sensor == ImuSensor::accel;
      core::Timestamp& last = accel ? tally.last_accel : tally.last_gyro;
      if (last.ns >= 0) {
        if (s.time <= last) ++tally.non_monotonic;
        if (s.time - last > tally.max_gap) tally.max_gap = s.time - last;
      }
      last = s.time;
      if (accel) {
        ++tally.accel;
        tally.accel_sum.x += s.value.x;
        tally.accel_sum.y += s.value.y;
        tally.accel_sum.z += s.value.z;
        tally.accel_z_sq += s.value.z * s.value.z;
        tally.max_abs_accel = std::max({tally.max_abs_accel, std::abs(s.value.x), std::abs(s.value.y),
                                        std::abs(s.value.z)});
        tally.temperature_c = s.temperature_c;
        if (check_grid && ((s.time - grid_origin).ns % 500'000) != 0) ++tally.off_grid;
      } else {
        ++tally.gyro;
        tally.gyro_sum.x += s.value.x;
        tally.gyro_sum.y += s.value.y;
        tally.gyro_sum.z += s.value.z;
        tally.gyro_temperature_c = s.temperature_c;
      }
    }
  }
  void new_window() {
    const Tally fresh;
    const core::Timestamp a = tally.last_accel;
    const core::Timestamp g = tally.last_gyro;
    tally = fresh;
    tally.last_accel = a;
    tally.last_gyro = g;
  }
  bool streaming() const { return driver->state() == Bmi055State::read_fifo; }

  core::SimulatedClock clock;
  sim::Bmi055Emulator emu;
  hal::soft::SoftSpiDevice accel_spi;
  hal::soft::SoftSpiDevice gyro_spi;
  hal::soft::SoftGpioLine drdy;
  std::unique_ptr<Bmi055Driver> driver;
  Tally tally;
  bool check_grid = false;
  // The emulated accelerometer samples at 1.8 ms (its start-up) + 0.5 ms + k × 0.5 ms after each reset.
  core::Timestamp grid_origin = core::Timestamp{} + 2300_us;
};

TEST(Bmi055Driver, StartsAndStreamsTwoKilohertzOnBothDies) {
  Rig rig;
  EXPECT_EQ(rig.driver->name(), "imu0.driver");
  rig.run_for(40_ms);
  ASSERT_TRUE(rig.streaming()) << rig.driver->last_error();
  EXPECT_STREQ(rig.driver->last_error(), "");
  rig.run_for(1_s);  // settle
  rig.new_window();
  rig.check_grid = true;
  rig.run_for(2_s);
  const Tally& t = rig.tally;
  EXPECT_NEAR(static_cast<double>(t.accel), 4000.0, 10.0);
  EXPECT_NEAR(static_cast<double>(t.gyro), 4000.0, 10.0);
  EXPECT_EQ(t.non_monotonic, 0u);
  EXPECT_EQ(t.off_grid, 0u);  // edge-anchored stamps land on the true sample times
  EXPECT_LE(t.max_gap, 1_ms);
  const double n = static_cast<double>(t.accel);
  // Static, flat: (0, 0, +g) in the sensor frame. Noise 150 µg/√Hz × √1 kHz ≈ 0.047 m/s² per sample.
  EXPECT_NEAR(t.accel_sum.x / n, 0.0, 0.01);
  EXPECT_NEAR(t.accel_sum.y / n, 0.0, 0.01);
  EXPECT_NEAR(t.accel_sum.z / n, 9.80665, 0.01);
  const double sd_z = std::sqrt(t.accel_z_sq / n - (t.accel_sum.z / n) * (t.accel_sum.z / n));
  EXPECT_GT(sd_z, 0.02);
  EXPECT_LT(sd_z, 0.08);
  const double ng = static_cast<double>(t.gyro);
  // 0.014 °/s/√Hz × √230 Hz ≈ 0.0037 rad/s per sample.
  EXPECT_NEAR(t.gyro_sum.x / ng, 0.0, 0.001);
  EXPECT_NEAR(t.gyro_sum.y / ng, 0.0, 0.001);
  EXPECT_NEAR(t.gyro_sum.z / ng, 0.0, 0.001);
  // Accelerometer-die temperature on both halves.
  EXPECT_DOUBLE_EQ(t.temperature_c, 25.0);
  EXPECT_DOUBLE_EQ(t.gyro_temperature_c, 25.0);
  const Bmi055Stats s = rig.driver->stats();
  EXPECT_DOUBLE_EQ(s.temperature_c, 25.0);
  EXPECT_EQ(s.drdy_missed, 0u);
  EXPECT_EQ(s.fifo_overruns, 0u);
  EXPECT_EQ(s.resets, 1u);
  EXPECT_EQ(s.error_count, 0u);
  EXPECT_EQ(s.queue_drops, 0u);
  EXPECT_NEAR(static_cast<double>(s.drdy_edges), (3040.0 - 32.0) / 4.0, 2.0);  // one edge per 8 frames
  EXPECT_EQ(s.drdy_edges, s.fifo_reads);  // every read was started by an edge
  EXPECT_DOUBLE_EQ(s.accel_rate_hz, 2000.0);
}

TEST(Bmi055Driver, FullScaleAndInt16MinAreFlaggedAndColdTemperatureRead) {
  sim::Bmi055EmulatorConfig cfg;
  cfg.motion.linear_accel_sensor_mps2 = {0.0, 0.0, -200.0};  // -20 g on z (with +1 g gravity): beyond ±16 g
  cfg.motion.angular_rate_radps = {0.0, 0.0, -40.0};          // -2292 °/s: the gyro reads INT16_MIN
  cfg.temperature_c = -10.0;
  Rig rig(cfg);
  rig.run_for(500_ms);
  ASSERT_TRUE(rig.streaming());
  std::uint64_t saturated_gyro = 0;
  std::uint64_t saturated_accel = 0;
  ImuSample s;
  for (int i = 0; i < 100; ++i) {
    rig.clock.advance_to(rig.clock.now() + 1_ms);
    rig.driver->step(rig.clock.now());
    while (rig.driver->samples().try_pop(s)) {
      EXPECT_TRUE(s.saturated);
      EXPECT_DOUBLE_EQ(s.temperature_c, -10.0);
      if (s.sensor == ImuSensor::gyro) {
        ++saturated_gyro;
        EXPECT_DOUBLE_EQ(s.value.z, -32767.0 * gyro_radps_per_lsb(0x00));
      } else {
        ++saturated_accel;
        EXPECT_DOUBLE_EQ(s.value.z, -2047.0 * accel_mps2_per_lsb(0x0C));
      }
    }
  }
  EXPECT_GT(saturated_gyro, 150u);
  EXPECT_GT(saturated_accel, 150u);
  EXPECT_GT(rig.driver->stats().saturated_samples, 300u);
  EXPECT_EQ(rig.driver->stats().empty_frames, 0u);  // INT16_MIN on one axis is data, not an empty FIFO
}

TEST(Bmi055Driver, GyroStampsAreWithinHalfAPeriodOfTheTrueSampleTimes) {
  sim::Bmi055EmulatorConfig cfg;
  cfg.gyro_reset_delay = 29'700_us;  // puts the gyro's sampling grid 0.2 ms off the driver's 1 ms steps
  Rig rig(cfg);
  rig.run_for(32_ms);  // reset at 1 ms; gyro id at 31 ms; configure (FIFO cleared) at 32 ms
  ASSERT_TRUE(rig.streaming()) << rig.driver->last_error();
  // Gyro samples at 1 + 29.7 + 0.5 (k + 1) ms; the first one after the clear is at 32.2 ms.
  const core::Timestamp first = core::Timestamp{} + 32'200_us;
  std::int64_t n = 0;
  core::Duration worst{};
  ImuSample s;
  for (int i = 0; i < 2000; ++i) {
    rig.clock.advance_to(rig.clock.now() + 1_ms);
    rig.driver->step(rig.clock.now());
    while (rig.driver->samples().try_pop(s)) {
      if (s.sensor != ImuSensor::gyro) continue;
      const core::Duration error = s.time - (first + 500_us * n++);
      worst = std::max(worst, error < core::Duration{} ? -error : error);
    }
  }
  EXPECT_GT(n, 3900);
  EXPECT_LE(worst, 250_us);
}

TEST(Bmi055Driver, WorksOnI2cToo) {
  core::SimulatedClock clock;
  sim::Bmi055Emulator emu;
  hal::soft::SoftI2cDevice accel("soft:i2c-1:0x18", 0x18, clock, emu.accel_bus());
  hal::soft::SoftI2cDevice gyro("soft:i2c-1:0x68", 0x68, clock, emu.gyro_bus());
  auto driver = std::make_unique<Bmi055Driver>("imu0", accel, gyro, nullptr, clock);
  std::uint64_t n = 0;
  for (int i = 0; i < 1000; ++i) {
    clock.advance_to(clock.now() + 1_ms);
    driver->step(clock.now());
    ImuSample s;
    while (driver->samples().try_pop(s)) ++n;
  }
  EXPECT_EQ(driver->state(), Bmi055State::read_fifo) << driver->last_error();
  EXPECT_NEAR(static_cast<double>(n), 2 * 2000 * 0.97, 40.0);
  EXPECT_EQ(driver->stats().drdy_missed, 0u);  // no line configured: plain polling is not a miss
}

TEST(Bmi055Driver, MeasuresTheOutputRateOfEachDie) {
  sim::Bmi055EmulatorConfig cfg;
  cfg.accel_clock_error_ppm = 1000.0;   // 2002 Hz
  cfg.gyro_clock_error_ppm = -1500.0;   // 1997 Hz
  Rig rig(cfg);
  rig.run_for(3500_ms, 500_us);
  const Bmi055Stats s = rig.driver->stats();
  EXPECT_NEAR(s.accel_rate_hz, 2002.0, 0.2);
  EXPECT_NEAR(s.gyro_rate_hz, 1997.0, 1.0);
  EXPECT_EQ(rig.tally.non_monotonic, 0u);
}

TEST(Bmi055Driver, CorruptedRangeRegisterIsFoundResetAndStreamingResumes) {
  Rig rig;
  rig.run_for(500_ms);
  ASSERT_TRUE(rig.streaming());
  rig.emu.die(sim::Bmi055DieKind::accel).corrupt_register(0x0F, 0x03);  // ±2 g: 8× the counts
  rig.run_for(200_ms);
  Bmi055Stats s = rig.driver->stats();
  EXPECT_EQ(s.register_faults, 1u);
  EXPECT_EQ(s.bus_faults, 0u);  // the chip id still read right
  EXPECT_EQ(s.resets, 2u);
  EXPECT_NE(std::strstr(rig.driver->last_error(), "accel soft:spi0.0: register check failed: register 0x0F reads 0x03"),
            nullptr)
      << rig.driver->last_error();
  ASSERT_TRUE(rig.streaming());
  rig.new_window();
  rig.run_for(1_s);
  EXPECT_NEAR(static_cast<double>(rig.tally.accel), 2000.0, 10.0);
  EXPECT_NEAR(rig.tally.accel_sum.z / static_cast<double>(rig.tally.accel), 9.80665, 0.01);
  EXPECT_LT(rig.tally.max_abs_accel, 12.0);
  EXPECT_EQ(rig.tally.non_monotonic, 0u);
  s = rig.driver->stats();
  EXPECT_EQ(s.register_faults, 1u);
  EXPECT_GT(s.error_count, 0u);
}

TEST(Bmi055Driver, DeadInterruptPinFallsBackToPollingAndCountsMisses) {
  Rig rig;
  rig.run_for(300_ms);
  ASSERT_TRUE(rig.streaming());
  EXPECT_EQ(rig.driver->stats().drdy_missed, 0u);
  rig.emu.set_interrupts_dead(true);
  rig.new_window();
  rig.run_for(2_s);
  const Bmi055Stats s = rig.driver->stats();
  EXPECT_NEAR(static_cast<double>(rig.tally.accel), 4000.0, 20.0);
  EXPECT_NEAR(static_cast<double>(rig.tally.gyro), 4000.0, 20.0);
  EXPECT_GT(s.drdy_missed, 200u);  // a poll every ~8 ms (2 × the 4 ms FIFO interval)
  EXPECT_EQ(s.fifo_overruns, 0u);
  EXPECT_EQ(s.resets, 1u);
  EXPECT_EQ(rig.tally.non_monotonic, 0u);
  EXPECT_LE(rig.tally.max_gap, 1_ms);
  // Every published sample carries the error count.
  ImuSample sample;
  rig.run_for(10_ms);
  EXPECT_GT(rig.driver->stats().error_count, 200u);
  (void)sample;
}

TEST(Bmi055Driver, OccasionalFailedTransfersAreCountedWithoutAReset) {
  hal::soft::FaultPlan faults;
  faults.drop_probability = 0.02;  // 2 % of gyro transfers fail (NAK / bad transfer)
  faults.seed = 5;
  Rig rig({}, faults);
  rig.run_for(2_s);
  ASSERT_TRUE(rig.streaming()) << rig.driver->last_error();
  rig.new_window();
  rig.run_for(2_s);
  const Bmi055Stats s = rig.driver->stats();
  EXPECT_GT(s.transfer_errors, 10u);
  EXPECT_EQ(s.resets, 1u);  // the leaky failure counter forgives isolated failures
  EXPECT_EQ(s.register_faults, 0u);
  // A failed FIFO read leaves the frames in the FIFO for the next cycle: nothing is lost.
  EXPECT_NEAR(static_cast<double>(rig.tally.gyro), 4000.0, 40.0);
  EXPECT_EQ(rig.tally.non_monotonic, 0u);
}

TEST(Bmi055Driver, FifoOverrunWhenTheReaderStallsResetsAndRecovers) {
  Rig rig;
  rig.run_for(300_ms);
  ASSERT_TRUE(rig.streaming());
  // The reader stalls 40 ms: the 32-frame accel FIFO (16 ms) fills and flags overrun.
  rig.clock.advance_to(rig.clock.now() + 40_ms);
  rig.run_for(1_ms);
  Bmi055Stats s = rig.driver->stats();
  EXPECT_EQ(s.fifo_overruns, 1u);
  EXPECT_NE(std::strstr(rig.driver->last_error(), "accel soft:spi0.0: FIFO overrun"), nullptr)
      << rig.driver->last_error();
  rig.run_for(100_ms);
  s = rig.driver->stats();
  EXPECT_EQ(s.resets, 2u);
  ASSERT_TRUE(rig.streaming());
  rig.new_window();
  rig.run_for(1_s);
  EXPECT_NEAR(static_cast<double>(rig.tally.accel), 2000.0, 10.0);
  EXPECT_EQ(rig.driver->stats().fifo_overruns, 1u);
}

TEST(Bmi055Driver, BadChipIdAtStartNamesTheDeviceAndRetries) {
  Rig rig;
  rig.emu.die(sim::Bmi055DieKind::gyro).force_chip_id(0x00);
  rig.run_for(500_ms);
  EXPECT_FALSE(rig.streaming());
  Bmi055Stats s = rig.driver->stats();
  EXPECT_GE(s.chip_id_errors, 3u);  // one attempt per 30 ms wait + 100 ms back-off
  EXPECT_EQ(s.resets, s.chip_id_errors + 1 - (rig.driver->state() == Bmi055State::backoff ? 1 : 0));
  EXPECT_STREQ(rig.driver->last_error(),
               "bmi055 imu0: gyro soft:spi0.1: chip id check failed: read 0x00, expected 0x0F");
  EXPECT_EQ(rig.tally.accel + rig.tally.gyro, 0u);
  rig.emu.die(sim::Bmi055DieKind::gyro).force_chip_id(std::nullopt);
  rig.run_for(300_ms);
  ASSERT_TRUE(rig.streaming());
  EXPECT_GT(rig.tally.accel, 200u);
  EXPECT_GT(rig.tally.gyro, 200u);
}

TEST(Bmi055Driver, WaitsTheResetTimesOnTheClock) {
  Rig rig;
  rig.run_for(25_ms);  // the first step, at 1 ms, resets
  EXPECT_EQ(rig.driver->state(), Bmi055State::wait_reset);
  rig.run_for(1_ms);  // accel checked 25 ms after the reset; the gyro needs 30
  EXPECT_EQ(rig.driver->state(), Bmi055State::check_id);
  rig.run_for(4_ms);
  EXPECT_EQ(rig.driver->state(), Bmi055State::check_id);
  rig.run_for(1_ms);
  EXPECT_EQ(rig.driver->state(), Bmi055State::configure);
  rig.run_for(1_ms);
  EXPECT_EQ(rig.driver->state(), Bmi055State::read_fifo) << rig.driver->last_error();
}

TEST(Bmi055Driver, ShutdownSuspendsBothDies) {
  Rig rig;
  rig.run_for(100_ms);
  ASSERT_TRUE(rig.streaming());
  rig.driver->shutdown();
  EXPECT_EQ(rig.driver->state(), Bmi055State::stopped);
  rig.run_for(1_ms);
  const auto sampled = rig.emu.die(sim::Bmi055DieKind::accel).counters().frames_sampled;
  const auto gyro_sampled = rig.emu.die(sim::Bmi055DieKind::gyro).counters().frames_sampled;
  rig.run_for(100_ms);
  // The emulator samples lazily: touch both dies so that they catch up to now.
  EXPECT_EQ(rig.accel_spi.read_register(0x00).value_or(0), 0xFA);
  EXPECT_EQ(rig.gyro_spi.read_register(0x00).value_or(0), 0x0F);
  EXPECT_EQ(rig.emu.die(sim::Bmi055DieKind::accel).counters().frames_sampled, sampled);
  EXPECT_EQ(rig.emu.die(sim::Bmi055DieKind::gyro).counters().frames_sampled, gyro_sampled);
  EXPECT_EQ(rig.emu.die(sim::Bmi055DieKind::accel).register_value(0x11), 0x80);
}

TEST(Bmi055Driver, NoAllocationsOverTenSecondsIncludingARecovery) {
  Rig rig;
  rig.run_for(1_s);
  ASSERT_TRUE(rig.streaming());
  std::uint64_t allocations = 0;
  {
    core::ScopedAllocationFreeze freeze;
    rig.run_for(5_s, 500_us);
    rig.emu.die(sim::Bmi055DieKind::gyro).corrupt_register(0x0F, 0x01);
    rig.run_for(5_s, 500_us);
    allocations = freeze.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.driver->stats().register_faults, 1u);
  EXPECT_TRUE(rig.streaming());
  EXPECT_GT(rig.tally.accel, 19'000u);
}

}  // namespace
}  // namespace strata::drivers::bmi055
