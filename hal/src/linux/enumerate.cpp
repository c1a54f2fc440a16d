#include "strata/hal/linux/enumerate.hpp"

#include <libusb.h>

#include <algorithm>
#include <fstream>

namespace strata::hal::linux_backend {

namespace {

std::string known_usb_device(std::uint16_t vendor, std::uint16_t product) {
  if (vendor == 0x8086 && product == 0x0B3A) return "Intel RealSense D435i";
  if (vendor == 0x8086 && product == 0x0B07) return "Intel RealSense D435 (no IMU)";
  if (vendor == 0x10C4 && product == 0xEA60) return "CP210x USB-serial (Slamtec RPLIDAR adapter)";
  if (vendor == 0x1546) return "u-blox GNSS receiver";
  return "";
}

}  // namespace

core::InitResult<std::vector<UsbDeviceInfo>> list_usb_devices() {
  libusb_context* context = nullptr;
  const int rc = libusb_init(&context);
  if (rc != 0) {
    return core::InitError{core::ErrorCode::io_error, std::string("usb: libusb_init failed: ") + libusb_strerror(rc)};
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(context, &list);
  std::vector<UsbDeviceInfo> found;
  for (ssize_t i = 0; i < count; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
    found.push_back(UsbDeviceInfo{d.idVendor, d.idProduct, libusb_get_bus_number(list[i]),
                                  libusb_get_device_address(list[i]), known_usb_device(d.idVendor, d.idProduct)});
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  libusb_exit(context);
  if (count < 0) {
    return core::InitError{core::ErrorCode::io_error,
                           std::string("usb: listing devices failed: ") + libusb_strerror(static_cast<int>(count))};
  }
  return found;
}

std::vector<std::string> list_can_interfaces(const std::filesystem::path& sysfs_net) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(sysfs_net, ec)) {
    std::ifstream type_file(entry.path() / "type");
    int type = 0;
    if (type_file >> type && type == 280) found.push_back(entry.path().filename().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> list_device_nodes(const std::vector<std::string>& prefixes, const std::filesystem::path& dev) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dev, ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& p : prefixes) {
      if (name.rfind(p, 0) == 0) {
        found.push_back(entry.path().string());
        break;
      }
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace strata::hal::linux_backend
