#pragma once
// One planar laser scan as the front-end receives it: beam i points at angle_min + i * increment in the
// laser frame (x forward, y left, counter-clockwise positive); readings outside [range_min, range_max)
// are no-returns. The view does not own the ranges: a log reader or a driver's sample keeps them.
#include <span>

namespace strata::estimator::slam2d {

struct LaserScanView {
  double time_s = 0.0;
  float angle_min_rad = 0.0F;
  float angle_increment_rad = 0.0F;
  float range_min_m = 0.0F;
  float range_max_m = 0.0F;
  std::span<const float> ranges_m;
};

}  // namespace strata::estimator::slam2d
