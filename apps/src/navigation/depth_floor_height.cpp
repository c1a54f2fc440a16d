#include "strata/apps/navigation/depth_floor_height.hpp"

#include <algorithm>
#include <cmath>

#include "strata/estimator/math/so3.hpp"

namespace strata::apps {

std::optional<double> DepthFloorHeight::height_m(const DepthFrameView& frame, const Eigen::Matrix3d& R_world_body) {
  ++counts_.frames;
  const std::size_t pixels = static_cast<std::size_t>(std::max(frame.width, 0)) * static_cast<std::size_t>(std::max(frame.height, 0));
  if (frame.depth_mm.size() < pixels || !(frame.fx > 0.0 && frame.fy > 0.0)) {
    ++counts_.no_floor;
    return std::nullopt;
  }
  // Level frame: the attitude without its heading.
  const double yaw = estimator::euler_zyx_from_quat(estimator::Quat(R_world_body)).z();
  const Eigen::Matrix3d R_level_body = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_world_body;
  const Eigen::Matrix3d R_level_camera = R_level_body * T_body_depth_.linear();
  const Eigen::Vector3d p_level_camera = R_level_body * T_body_depth_.translation();
  std::size_t n = 0;
  const int stride = std::max(config_.stride_px, 1);
  for (int v = 0; v < frame.height; v += stride) {
    for (int u = 0; u < frame.width && n < kMaxSamples; u += stride) {
      const double d_m = frame.depth_mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(u)] * 1e-3;
      if (!(d_m >= config_.min_range_m && d_m <= config_.max_range_m)) continue;
      const Eigen::Vector3d ray((u - frame.cx) / frame.fx, (v - frame.cy) / frame.fy, 1.0);
      const double z = (p_level_camera + R_level_camera * (d_m * ray)).z();
      if (z < -config_.below_body_m) z_m_[n++] = z;
    }
  }
  if (n < config_.min_points) {
    ++counts_.no_floor;
    return std::nullopt;
  }
  const auto begin = z_m_.begin(), end = z_m_.begin() + static_cast<std::ptrdiff_t>(n);
  const auto p5 = begin + static_cast<std::ptrdiff_t>(n / 20);
  std::nth_element(begin, p5, end);
  const double low = *p5;
  // The cluster: candidates within the band above the 5th percentile (the floor), then its median.
  const auto cluster_end = std::partition(begin, end, [&](double z) { return z <= low + config_.cluster_band_m; });
  const auto count = cluster_end - begin;
  if (static_cast<std::size_t>(count) < config_.min_points / 2) {
    ++counts_.no_floor;
    return std::nullopt;
  }
  const auto mid = begin + count / 2;
  std::nth_element(begin, mid, cluster_end);
  return -*mid;
}

}  // namespace strata::apps
