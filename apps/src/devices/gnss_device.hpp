#pragma once
// Device kind `gnss`: a u-blox receiver (UBX NAV-PVT) on a serial port, its fix consumer, and in
// simulation the receiver emulator on a soft serial line.
#include <memory>

#include "strata/apps/device_runtime.hpp"

namespace strata::apps {

core::InitResult<std::unique_ptr<DeviceRuntime>> make_gnss_device(const DeviceConfig& config,
                                                                  const DeviceContext& context);

}  // namespace strata::apps
