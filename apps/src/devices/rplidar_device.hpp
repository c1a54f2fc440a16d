#pragma once
// Device kind `rplidar`: a Slamtec RPLIDAR A2 driver task, its revolution consumer, and in simulation
// the A2 emulator on a soft serial line.
#include <memory>

#include "strata/apps/device_runtime.hpp"

namespace strata::apps {

core::InitResult<std::unique_ptr<DeviceRuntime>> make_rplidar_device(const DeviceConfig& config,
                                                                     const DeviceContext& context);

}  // namespace strata::apps
