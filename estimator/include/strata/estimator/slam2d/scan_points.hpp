#pragma once
// From a laser scan to the point sets the front-end uses: points in the vehicle's base frame, a voxel
// filter for map insertion, and Cartographer's adaptive voxel filter (as coarse as possible while keeping
// enough points) for scan matching. Output vectors have their capacity reserved at start-up and are
// never grown past it.
#include "strata/estimator/slam2d/laser_scan.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace strata::estimator::slam2d {

struct ScanPointCounts {
  std::size_t valid = 0;        // returns kept
  std::size_t no_return = 0;    // at or above the scan's range_max, or below range_min
  std::size_t out_of_range = 0; // a return beyond the configured max range
  std::size_t non_finite = 0;   // NaN or infinite readings
  std::size_t dropped_full = 0; // no capacity left in the output
};

// Points of `scan` in the base frame: T_base_laser * (r cos a, r sin a). Readings outside
// [max(scan.range_min, min_range_m), min(scan.range_max, max_range_m)) are dropped and counted.
ScanPointCounts scan_to_points(const LaserScanView& scan, const Pose2d& T_base_laser, float min_range_m,
                               float max_range_m, std::vector<Eigen::Vector2f>& out_base);

// Keeps one point per voxel of `voxel_m` (the first in sorted order), sorting the points in place.
void voxel_filter(std::vector<Eigen::Vector2f>& points, float voxel_m);

// The coarsest voxel size up to `max_voxel_m` that keeps at least `min_points` (binary search), as
// Cartographer's adaptive voxel filter; `scratch` has the points' capacity.
void adaptive_voxel_filter(const std::vector<Eigen::Vector2f>& points, std::size_t min_points, float max_voxel_m,
                           std::vector<Eigen::Vector2f>& out, std::vector<Eigen::Vector2f>& scratch);

}  // namespace strata::estimator::slam2d
