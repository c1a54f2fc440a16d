#include "strata/apps/device_runtime.hpp"

#include "devices/d435i_device.hpp"
#include "devices/gimbal_device.hpp"
#include "strata/apps/devices/bmi055_device.hpp"
#include "devices/gnss_device.hpp"
#include "devices/rplidar_device.hpp"

namespace strata::apps {

const std::vector<DeviceKind>& device_kinds() {
  static const std::vector<DeviceKind> kinds = {
      {"bmi055", "Bosch BMI055 IMU (accelerometer + gyroscope) on SPI or I2C", &make_bmi055_device},
      {"d435i", "Intel RealSense D435i: IMU over HID, Z16 depth over UVC (no librealsense)", &make_d435i_device},
      {"gimbal", "nadir gimbal camera: DroneCAN gimbal on SocketCAN + V4L2 camera", &make_gimbal_device},
      {"gnss", "u-blox GNSS receiver (UBX NAV-PVT) on a serial port", &make_gnss_device},
      {"rplidar", "Slamtec RPLIDAR A2 (A2M8/A2M12) on a serial port", &make_rplidar_device},
  };
  return kinds;
}

core::InitStatus add_periodic_task(rtos_sim::Executive& executive, core::Task& task, core::Duration period,
                                   int priority, core::Duration modelled_cost) {
  rtos_sim::TaskSpec spec;
  spec.task = &task;
  spec.period = period;
  spec.priority = priority;
  spec.cost = modelled_cost;
  STRATA_CHECK(executive.add_task(spec));
  return core::Ok{};
}

core::InitResult<std::unique_ptr<DeviceRuntime>> make_device(const DeviceConfig& config, const DeviceContext& context) {
  std::string known;
  for (const DeviceKind& k : device_kinds()) {
    if (k.kind == config.kind) return k.make(config, context);
    known += (known.empty() ? "" : ", ") + std::string(k.kind);
  }
  return core::InitError{core::ErrorCode::config_error,
                         "config " + context.source.string() + ": device '" + config.name + "': kind '" + config.kind +
                             "' is not supported by this build (supported: " + (known.empty() ? "none" : known) + ")"};
}

}  // namespace strata::apps
