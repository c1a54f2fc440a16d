#include "strata/apps/mount_config.hpp"

#include <cmath>
#include <numbers>

namespace strata::apps {

namespace {
core::InitResult<Eigen::Vector3d> triple(const ConfigReader& r, const YAML::Node& node, const std::string& key,
                                         double limit) {
  if (!node.IsSequence() || node.size() != 3) return r.error(node, key, "expected three numbers, e.g. [0, 0, 0.1]");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      v[static_cast<Eigen::Index>(i)] = node[i].as<double>();
    } catch (const YAML::Exception&) {  // start-up only
      return r.error(node[i], key, "expected a number");
    }
    if (!std::isfinite(v[static_cast<Eigen::Index>(i)]) || std::abs(v[static_cast<Eigen::Index>(i)]) > limit) {
      return r.error(node[i], key, "out of range (|value| <= " + std::to_string(static_cast<int>(limit)) + ")");
    }
  }
  return v;
}
}  // namespace

core::InitResult<sim::SensorMount> read_mount(const ConfigReader& r, const YAML::Node& device, const sim::SensorMount& fallback) {
  const YAML::Node node = device["mount"];
  if (!node) return fallback;
  const ConfigReader m(r.source(), r.key_path("mount"));
  if (!node.IsMap()) return r.error(node, "mount", "expected {xyz_m: [x, y, z], rpy_deg: [r, p, y], time_offset_ms: t}");
  STRATA_CHECK(m.only_keys(node, {"xyz_m", "rpy_deg", "time_offset_ms"}));
  sim::SensorMount mount = fallback;
  if (node["xyz_m"]) {
    STRATA_TRY(xyz, triple(m, node["xyz_m"], "xyz_m", 100.0));
    mount.p_body_sensor_m = xyz;
  }
  if (node["rpy_deg"]) {
    STRATA_TRY(rpy, triple(m, node["rpy_deg"], "rpy_deg", 360.0));
    const Eigen::Vector3d rad = rpy * (std::numbers::pi / 180.0);
    mount.q_body_sensor = Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX());
  }
  STRATA_TRY(offset_ms, m.number_or(node, "time_offset_ms", fallback.time_offset_s * 1e3, -1000.0, 1000.0));
  mount.time_offset_s = offset_ms * 1e-3;
  return mount;
}

}  // namespace strata::apps
