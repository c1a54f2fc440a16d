// Every Linux backend reports a failed open as one sentence naming the device kind, the device and
// the reason. This machine has none of these devices, which is exactly the situation under test.
#include <gtest/gtest.h>

#include <string>

#include "strata/hal/linux/can.hpp"
#include "strata/hal/linux/gpio.hpp"
#include "strata/hal/linux/hid.hpp"
#include "strata/hal/linux/i2c.hpp"
#include "strata/hal/linux/spi.hpp"
#include "strata/hal/linux/usb.hpp"
#include "strata/hal/linux/video.hpp"

namespace strata::hal::linux_backend {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

template <typename R>
std::string failure_message(const R& result) {
  EXPECT_FALSE(result.ok()) << "the open unexpectedly succeeded";
  return result.ok() ? std::string() : result.error().message;
}

TEST(LinuxOpenFailure, SpiMissingNode) {
  const auto result = open_spi(SpiConfig{"/dev/spidev9.9", 10000000, 3});
  const std::string message = failure_message(result);
  EXPECT_TRUE(contains(message, "spi /dev/spidev9.9: open failed: No such file or directory (errno 2)")) << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::not_found);
}

TEST(LinuxOpenFailure, SpiOnANonSpiNodeNamesTheIoctl) {
  const std::string message = failure_message(open_spi(SpiConfig{"/dev/null", 1000000, 0}));
  EXPECT_TRUE(contains(message, "spi /dev/null: set SPI mode 0 failed")) << message;
  EXPECT_TRUE(contains(message, "errno")) << message;
}

TEST(LinuxOpenFailure, SpiBadModeIsAConfigError) {
  const auto result = open_spi(SpiConfig{"/dev/spidev0.0", 1000000, 4});
  const std::string message = failure_message(result);
  EXPECT_TRUE(contains(message, "spi /dev/spidev0.0: SPI mode must be 0..3")) << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::config_error);
}

TEST(LinuxOpenFailure, I2cMissingAdapter) {
  const std::string message = failure_message(open_i2c(I2cConfig{"/dev/i2c-99", 0x68}));
  EXPECT_TRUE(contains(message, "i2c /dev/i2c-99 address 0x68: open failed")) << message;
  EXPECT_TRUE(contains(message, "(errno 2)")) << message;
}

TEST(LinuxOpenFailure, I2cOnANonI2cNodeNamesTheIoctl) {
  const std::string message = failure_message(open_i2c(I2cConfig{"/dev/null", 0x18}));
  EXPECT_TRUE(contains(message, "i2c /dev/null address 0x18: query adapter functions failed")) << message;
}

TEST(LinuxOpenFailure, I2cReservedAddressIsAConfigError) {
  const std::string message = failure_message(open_i2c(I2cConfig{"/dev/i2c-1", 0x7c}));
  EXPECT_TRUE(contains(message, "i2c /dev/i2c-1 address 0x7c: not a 7-bit device address")) << message;
}

TEST(LinuxOpenFailure, GpioMissingChip) {
  const std::string message =
      failure_message(open_gpio_line(GpioConfig{"/dev/gpiochip99", 17, GpioEdgeKind::rising, "strata-test"}));
  EXPECT_TRUE(contains(message, "gpio /dev/gpiochip99 line 17: open chip failed")) << message;
  EXPECT_TRUE(contains(message, "errno")) << message;
}

TEST(LinuxOpenFailure, GpioOnANonChipNode) {
  const std::string message =
      failure_message(open_gpio_line(GpioConfig{"/dev/null", 3, GpioEdgeKind::both, "strata-test"}));
  EXPECT_TRUE(contains(message, "gpio /dev/null line 3: open chip failed")) << message;
  EXPECT_TRUE(contains(message, "errno")) << message;
}

TEST(LinuxOpenFailure, CanNameTooLongForAnInterface) {
  const auto result = open_can(CanConfig{"strata_no_such_can0"});
  const std::string message = failure_message(result);
  EXPECT_TRUE(contains(message, "can strata_no_such_can0: interface name must be 1..15 characters")) << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::config_error);
}

TEST(LinuxOpenFailure, CanMissingInterface) {
  const auto result = open_can(CanConfig{"strata_nocan0"});
  const std::string message = failure_message(result);
  EXPECT_TRUE(contains(message, "can strata_nocan0: find network interface failed: No such device (errno 19)"))
      << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::not_found);
}

TEST(LinuxOpenFailure, CanOnANonCanInterface) {
  // "lo" exists everywhere; without CAN support the socket fails, with it the bind does.
  const std::string message = failure_message(open_can(CanConfig{"lo"}));
  EXPECT_TRUE(contains(message, "can lo: open CAN_RAW socket failed") || contains(message, "can lo: bind failed"))
      << message;
  EXPECT_TRUE(contains(message, "errno")) << message;
}

TEST(LinuxOpenFailure, UsbNoSuchDevice) {
  const std::string message = failure_message(open_usb(UsbConfig{0xffff, 0xfffe, ""}));
  // Without a USB bus (containers) libusb cannot even start; with one, nothing matches.
  EXPECT_TRUE(contains(message, "usb ffff:fffe: no such device connected") ||
              contains(message, "usb ffff:fffe: libusb init failed"))
      << message;
}

TEST(LinuxOpenFailure, UsbWithSerialNamesTheSerial) {
  const std::string message = failure_message(open_usb(UsbConfig{0xffff, 0xfffe, "SN123"}));
  EXPECT_TRUE(contains(message, "usb ffff:fffe serial SN123: ")) << message;
}

TEST(LinuxOpenFailure, HidNoSuchDevice) {
  const std::string message = failure_message(open_hid(HidConfig{0xffff, 0xfffe, -1}));
  EXPECT_TRUE(contains(message, "hid ffff:fffe: no such device connected") ||
              contains(message, "hid ffff:fffe: hidapi init failed"))
      << message;
}

TEST(LinuxOpenFailure, HidInterfaceIsNamed) {
  const std::string message = failure_message(open_hid(HidConfig{0xffff, 0xfffe, 3}));
  EXPECT_TRUE(contains(message, "hid ffff:fffe interface 3: ")) << message;
}

TEST(LinuxOpenFailure, VideoMissingNode) {
  VideoConfig config;
  config.device_path = "/dev/video99";
  config.format = VideoFormat{640, 480, fourcc('Y', 'U', 'Y', 'V'), 30};
  const auto result = open_video(config);
  const std::string message = failure_message(result);
  EXPECT_TRUE(contains(message, "video /dev/video99: open failed: No such file or directory (errno 2)")) << message;
  EXPECT_EQ(result.error().code, core::ErrorCode::not_found);
}

TEST(LinuxOpenFailure, VideoOnANonV4l2NodeNamesTheIoctl) {
  VideoConfig config;
  config.device_path = "/dev/null";
  config.format = VideoFormat{640, 480, fourcc('G', 'R', 'E', 'Y'), 30};
  const std::string message = failure_message(open_video(config));
  EXPECT_TRUE(contains(message, "video /dev/null: query capabilities failed")) << message;
  EXPECT_TRUE(contains(message, "errno 25")) << message;
}

TEST(LinuxOpenFailure, VideoZeroSizeIsAConfigError) {
  VideoConfig config;
  config.device_path = "/dev/video0";
  config.format = VideoFormat{0, 480, fourcc('Y', 'U', 'Y', 'V'), 30};
  const std::string message = failure_message(open_video(config));
  EXPECT_TRUE(contains(message, "video /dev/video0: frame width and height must be positive")) << message;
}

}  // namespace
}  // namespace strata::hal::linux_backend
