#pragma once
// The body's height above the floor from one depth frame: pixels on a stride grid are back-projected
// (pinhole, the frame's intrinsics K: the D435i's depth stream is rectified, without distortion), carried into the body's level frame with its roll and
// pitch, and those well below the body (below_body_m) are floor candidates; the lower walls are too,
// so the floor is the lowest cluster: the candidates within cluster_band_m above their 5th
// percentile, whose median is the floor. Near returns only (max_range_m): the D435i's error grows
// with distance squared. A roadway's floor is taken as level, at the start's floor height (z = 0 in
// the simulated mine); a floor that climbs reads as a change of height.
// Fixed capacity: no allocation after construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Geometry>

namespace strata::apps {

struct DepthFrameView {
  int width = 0, height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels
  std::span<const std::uint16_t> depth_mm;        // row-major, 0: no depth
};

struct DepthFloorConfig {
  int stride_px = 4;
  double min_range_m = 0.3, max_range_m = 6.0;
  double below_body_m = 0.8;
  double cluster_band_m = 0.15;
  std::size_t min_points = 30;
};

struct DepthFloorCounts {
  std::uint64_t frames = 0;
  std::uint64_t no_floor = 0;  // too few floor points (looking up, or at a wall)
};

class DepthFloorHeight {
 public:
  static constexpr std::size_t kMaxSamples = 32768;

  DepthFloorHeight(const Eigen::Isometry3d& T_body_depth, const DepthFloorConfig& config)
      : T_body_depth_(T_body_depth), config_(config) {}

  // R_world_body: the body's attitude at the frame's capture (only roll and pitch matter). The height
  // of the body origin above the floor, or nothing.
  std::optional<double> height_m(const DepthFrameView& frame, const Eigen::Matrix3d& R_world_body);
  const DepthFloorCounts& counts() const { return counts_; }

 private:
  Eigen::Isometry3d T_body_depth_;
  DepthFloorConfig config_;
  std::array<double, kMaxSamples> z_m_{};
  DepthFloorCounts counts_;
};

}  // namespace strata::apps
