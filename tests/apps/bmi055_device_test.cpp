#include "strata/apps/devices/bmi055_device.hpp"

#include <gtest/gtest.h>

#include "strata/core/alloc_guard.hpp"
#include "strata/rtos_sim/sim_executive.hpp"

namespace strata::apps {
namespace {

using namespace core::literals;

DeviceConfig bmi055(const std::string& settings) { return DeviceConfig{"imu0", "bmi055", YAML::Load(settings)}; }

TEST(Bmi055Device, RunsOnTheSimBackendWithoutAllocation) {
  core::SimulatedClock clock;
  rtos_sim::SimExecutive executive(clock, 3);
  const DeviceContext context{Backend::sim, &clock, 3, "bmi055_device_test.yaml"};
  auto device = make_bmi055_device(bmi055("{bus: spi, period_ms: 1}"), context);
  ASSERT_TRUE(device.ok()) << device.error().message;
  ASSERT_TRUE(device.value()->register_tasks(executive).ok());
  EXPECT_EQ(device.value()->kind(), "bmi055");
  executive.run_for(1_s);
  std::uint64_t allocations = 0;
  {
    core::ScopedAllocationFreeze freeze;
    executive.run_for(10_s);
    allocations = freeze.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  const DeviceHealth h = device.value()->health();
  EXPECT_TRUE(h.connected);
  EXPECT_NEAR(static_cast<double>(h.samples), 2.0 * 2000.0 * (11.0 - 0.032), 100.0);
  EXPECT_EQ(h.drops, 0u);
  EXPECT_EQ(h.errors, 0u);
  device.value()->shutdown();
  EXPECT_FALSE(device.value()->health().connected);
}

TEST(Bmi055Device, RunsOnI2cToo) {
  core::SimulatedClock clock;
  rtos_sim::SimExecutive executive(clock, 3);
  const DeviceContext context{Backend::sim, &clock, 3, "bmi055_device_test.yaml"};
  auto device = make_bmi055_device(bmi055("{bus: i2c, period_ms: 2}"), context);
  ASSERT_TRUE(device.ok()) << device.error().message;
  ASSERT_TRUE(device.value()->register_tasks(executive).ok());
  executive.run_for(2_s);
  EXPECT_TRUE(device.value()->health().connected);
  EXPECT_GT(device.value()->health().samples, 7000u);
}

TEST(Bmi055Device, SettingsAreChecked) {
  core::SimulatedClock clock;
  const DeviceContext context{Backend::sim, &clock, 3, "imu.yaml"};
  auto bad_bus = make_bmi055_device(bmi055("{bus: can}"), context);
  ASSERT_FALSE(bad_bus.ok());
  EXPECT_NE(bad_bus.error().message.find("devices.imu0.bus"), std::string::npos) << bad_bus.error().message;
  EXPECT_NE(bad_bus.error().message.find("'spi' or 'i2c'"), std::string::npos) << bad_bus.error().message;
  auto typo = make_bmi055_device(bmi055("{acel_path: /dev/spidev0.0}"), context);
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().message.find("acel_path"), std::string::npos) << typo.error().message;
  auto slow = make_bmi055_device(bmi055("{period_ms: 10}"), context);
  ASSERT_FALSE(slow.ok());
  EXPECT_NE(slow.error().message.find("period_ms"), std::string::npos) << slow.error().message;
}

TEST(Bmi055Device, LinuxBackendNamesWhatIsMissingOrCannotOpen) {
  core::MonotonicClock clock;
  const DeviceContext context{Backend::linux_os, &clock, 1, "imu.yaml"};
  auto missing = make_bmi055_device(bmi055("{bus: spi}"), context);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("accel_path"), std::string::npos) << missing.error().message;
  auto absent = make_bmi055_device(
      bmi055("{bus: spi, accel_path: /nonexistent/spidev9.0, gyro_path: /nonexistent/spidev9.1}"), context);
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(absent.error().message.find("bmi055 imu0: "), std::string::npos) << absent.error().message;
  EXPECT_NE(absent.error().message.find("/nonexistent/spidev9.0"), std::string::npos) << absent.error().message;
}

}  // namespace
}  // namespace strata::apps
