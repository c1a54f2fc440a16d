#pragma once
// Device kind `d435i`: an Intel RealSense D435i without librealsense — its IMU over HID and its depth
// stream over UVC bulk transfers (libusb), each with its driver task and a consumer; in simulation one
// emulator behind a soft HID device and a soft USB device.
#include <memory>

#include "strata/apps/device_runtime.hpp"

namespace strata::apps {

core::InitResult<std::unique_ptr<DeviceRuntime>> make_d435i_device(const DeviceConfig& config,
                                                                   const DeviceContext& context);

}  // namespace strata::apps
