#include "strata/estimator/slam2d/scan_points.hpp"

#include <algorithm>
#include <cmath>

namespace strata::estimator::slam2d {

ScanPointCounts scan_to_points(const LaserScanView& scan, const Pose2d& T_base_laser, float min_range_m,
                               float max_range_m, std::vector<Eigen::Vector2f>& out_base) {
  ScanPointCounts counts;
  out_base.clear();
  const float lower_m = std::max(scan.range_min_m, min_range_m);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r)) {
      ++counts.non_finite;
      continue;
    }
    if (r >= scan.range_max_m || r < lower_m) {
      ++counts.no_return;
      continue;
    }
    if (r >= max_range_m) {
      ++counts.out_of_range;
      continue;
    }
    if (out_base.size() == out_base.capacity()) {
      ++counts.dropped_full;
      continue;
    }
    const double angle = static_cast<double>(scan.angle_min_rad) +
                         static_cast<double>(i) * static_cast<double>(scan.angle_increment_rad);
    const Eigen::Vector2d laser_point(static_cast<double>(r) * std::cos(angle), static_cast<double>(r) * std::sin(angle));
    out_base.push_back((T_base_laser * laser_point).cast<float>());
    ++counts.valid;
  }
  return counts;
}

namespace {

struct VoxelKey {
  long x;
  long y;
  bool operator==(const VoxelKey&) const = default;
};

VoxelKey key_of(const Eigen::Vector2f& p, float voxel_m) {
  return {std::lround(std::floor(p.x() / voxel_m)), std::lround(std::floor(p.y() / voxel_m))};
}

// Filters `points` in place (sorting them by voxel, then by x and y inside a voxel, so the result does
// not depend on the input order).
void filter_in_place(std::vector<Eigen::Vector2f>& points, float voxel_m) {
  std::sort(points.begin(), points.end(), [voxel_m](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    const VoxelKey ka = key_of(a, voxel_m);
    const VoxelKey kb = key_of(b, voxel_m);
    if (ka.x != kb.x) return ka.x < kb.x;
    if (ka.y != kb.y) return ka.y < kb.y;
    if (a.x() != b.x()) return a.x() < b.x();
    return a.y() < b.y();
  });
  auto last = std::unique(points.begin(), points.end(), [voxel_m](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return key_of(a, voxel_m) == key_of(b, voxel_m);
  });
  points.erase(last, points.end());
}

}  // namespace

void voxel_filter(std::vector<Eigen::Vector2f>& points, float voxel_m) {
  if (voxel_m > 0.0F) filter_in_place(points, voxel_m);
}

void adaptive_voxel_filter(const std::vector<Eigen::Vector2f>& points, std::size_t min_points, float max_voxel_m,
                           std::vector<Eigen::Vector2f>& out, std::vector<Eigen::Vector2f>& scratch) {
  out.assign(points.begin(), points.end());
  if (points.size() <= min_points) return;
  scratch.assign(points.begin(), points.end());
  filter_in_place(scratch, max_voxel_m);
  if (scratch.size() >= min_points) {
    out.swap(scratch);
    return;
  }
  // The coarsest size keeping min_points lies in (0, max_voxel_m): halve until it keeps enough, then bisect.
  float high_m = max_voxel_m;
  float low_m = max_voxel_m / 2.0F;
  for (int i = 0; i < 16; ++i) {
    scratch.assign(points.begin(), points.end());
    filter_in_place(scratch, low_m);
    if (scratch.size() >= min_points) break;
    high_m = low_m;
    low_m /= 2.0F;
  }
  out.swap(scratch);  // keeps min_points at low_m
  while (high_m / low_m > 1.1F) {
    const float mid_m = (low_m + high_m) / 2.0F;
    scratch.assign(points.begin(), points.end());
    filter_in_place(scratch, mid_m);
    if (scratch.size() >= min_points) {
      low_m = mid_m;
      out.swap(scratch);
    } else {
      high_m = mid_m;
    }
  }
}

}  // namespace strata::estimator::slam2d
