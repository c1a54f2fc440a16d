#pragma once
// A device's `mount:` key - where its sensor sits on the vehicle (docs/configuration.md):
//   mount: {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw], time_offset_ms: t}
// xyz_m is the sensor origin in the body frame (FLU); rpy_deg rotates the sensor frame into the body
// (R_body_sensor = Rz(yaw) Ry(pitch) Rx(roll)); time_offset_ms is how far the sensor's clock runs
// behind the truth. In simulation the emulators follow the flight through it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "strata/apps/config.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace strata::apps {

// The rotation of a camera's optical frame (x right, y down, z forward) looking along the body's +x.
inline Eigen::Quaterniond q_body_forward_optical() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);  // optical x (right) = body -y
  R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);  // optical y (down) = body -z
  R.col(2) = Eigen::Vector3d(1.0, 0.0, 0.0);   // optical z (forward) = body +x
  return Eigen::Quaterniond(R);
}

// `fallback` when the key is absent.
core::InitResult<sim::SensorMount> read_mount(const ConfigReader& r, const YAML::Node& device, const sim::SensorMount& fallback);

}  // namespace strata::apps
