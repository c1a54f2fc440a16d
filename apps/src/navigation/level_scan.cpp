#include "strata/apps/navigation/level_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/estimator/math/so3.hpp"

namespace strata::apps {

namespace {

// The RPLIDAR's beam at clockwise device angle theta, in its own frame (x at angle 0, z up).
Eigen::Vector3d beam(double theta_rad) { return {std::cos(theta_rad), -std::sin(theta_rad), 0.0}; }

// The heading-only rotation of a body orientation (its Z-Y-X yaw).
Eigen::Matrix3d heading_of(const Eigen::Matrix3d& R_world_body) {
  const double yaw = estimator::euler_zyx_from_quat(estimator::Quat(R_world_body)).z();
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

core::Timestamp RevolutionView::end() const {
  const std::size_t n = ranges_m.size();
  return t0 + core::Duration::from_seconds(n > 1 ? time_increment_s * static_cast<double>(n - 1) : 0.0);
}

bool LevelScan::return_of(const RevolutionView& rev, std::size_t i, Eigen::Vector3d& p_lidar_m) {
  ++counts_.returns;
  const double r = static_cast<double>(rev.ranges_m[i]);
  if (!(r > 0.0 && r <= max_range_m_)) {
    ++counts_.no_return;
    return false;
  }
  p_lidar_m = r * beam(rev.angle_min_rad + rev.angle_increment_rad * static_cast<double>(i));
  return true;
}

void LevelScan::clear_bins() { ranges_m_.fill(std::numeric_limits<float>::infinity()); }

void LevelScan::bin(double x_m, double y_m) {
  const double bearing = std::atan2(y_m, x_m);
  auto k = static_cast<std::size_t>((bearing + 3.14159265358979323846) / angle_increment_rad());
  if (k >= kLevelScanBins) k = kLevelScanBins - 1;
  const auto r = static_cast<float>(std::hypot(x_m, y_m));
  if (r < ranges_m_[k]) ranges_m_[k] = r;
  ++counts_.kept;
}

bool LevelScan::build(const RevolutionView& rev, const PoseAt& pose_at) {
  clear_bins();
  if (!pose_at(rev.end(), T_world_end_)) return false;
  // The level frame at the end: the body's position and heading, z up.
  const Eigen::Matrix3d R_level_world = heading_of(T_world_end_.linear()).transpose();
  const Eigen::Vector3d origin_world = T_world_end_.translation();
  const double lidar_height_m = (T_world_end_ * T_body_lidar_).translation().z() - origin_world.z();
  const std::size_t n = std::min(rev.ranges_m.size(), kMaxScanBeams);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p_lidar;
    if (!return_of(rev, i, p_lidar)) continue;
    Eigen::Isometry3d T_world_body;
    const core::Timestamp t = rev.t0 + core::Duration::from_seconds(rev.time_increment_s * static_cast<double>(i));
    if (!pose_at(t, T_world_body)) {
      ++counts_.no_pose;
      continue;
    }
    const Eigen::Vector3d p_world = T_world_body * (T_body_lidar_ * p_lidar);
    const Eigen::Vector3d p_level = R_level_world * (p_world - origin_world);
    if (!p_level.allFinite()) {
      ++counts_.no_pose;  // a pose that is not a pose
      continue;
    }
    if (std::abs(p_level.z() - lidar_height_m) > level_band_m_) {
      ++counts_.off_level;
      continue;
    }
    bin(p_level.x(), p_level.y());
  }
  return true;
}

void LevelScan::build_unlevelled(const RevolutionView& rev) {
  clear_bins();
  const std::size_t n = std::min(rev.ranges_m.size(), kMaxScanBeams);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p_lidar;
    if (!return_of(rev, i, p_lidar)) continue;
    const Eigen::Vector3d p_body = T_body_lidar_ * p_lidar;
    bin(p_body.x(), p_body.y());
  }
}

}  // namespace strata::apps
