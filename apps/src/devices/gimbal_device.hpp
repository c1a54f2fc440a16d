#pragma once
// Device kind `gimbal`: a nadir gimbal camera — the DroneCAN gimbal driver holding nadir, the camera's
// frames paired with the gimbal attitude at their capture time, and a consumer that takes them. In
// simulation: an emulated DroneCAN gimbal node on a soft CAN bus and a test-pattern camera.
#include <memory>

#include "strata/apps/device_runtime.hpp"

namespace strata::apps {

core::InitResult<std::unique_ptr<DeviceRuntime>> make_gimbal_device(const DeviceConfig& config,
                                                                    const DeviceContext& context);

}  // namespace strata::apps
