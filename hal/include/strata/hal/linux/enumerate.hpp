#pragma once
// What the board has: USB devices (libusb), CAN interfaces, serial ports, V4L2 cameras, SPI, I2C and
// GPIO nodes. For `strata probe devices` and start-up diagnostics; allocates freely (not real time).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/core/status.hpp"

namespace strata::hal::linux_backend {

struct UsbDeviceInfo {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::uint8_t bus = 0;
  std::uint8_t address = 0;
  std::string known_as;  // e.g. "Intel RealSense D435i" for devices Strata drives; empty otherwise
};

core::InitResult<std::vector<UsbDeviceInfo>> list_usb_devices();

// Network interfaces whose type is ARPHRD_CAN (280), read from `sysfs_net` (/sys/class/net).
std::vector<std::string> list_can_interfaces(const std::filesystem::path& sysfs_net = "/sys/class/net");

// Device nodes in `dev` (/dev) whose names start with one of `prefixes`, sorted.
std::vector<std::string> list_device_nodes(const std::vector<std::string>& prefixes,
                                           const std::filesystem::path& dev = "/dev");

}  // namespace strata::hal::linux_backend
