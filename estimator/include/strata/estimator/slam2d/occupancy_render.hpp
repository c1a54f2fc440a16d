#pragma once
// The whole map of a 2D SLAM run as one probability grid: every node's points inserted again at its
// optimised pose, so the picture shows what the optimised trajectory implies (a drift seam shows as a
// doubled wall). Offline output: allocates the grid.
#include "strata/estimator/slam2d/lidar_slam2d.hpp"
#include "strata/estimator/slam2d/probability_grid.hpp"

#include <cstdint>
#include <vector>

namespace strata::estimator::slam2d {

struct OccupancyImage {
  GridLimits limits;
  std::vector<std::uint16_t> cells;  // row y = 0 at min_y
  ProbabilityGrid grid;              // a view over `cells`
};

// margin_m around the nodes' positions and their points; false (and an empty image) without nodes.
bool render_occupancy(const LidarSlam2d& slam, double resolution_m, double margin_m, OccupancyImage& out);

// Binary PGM (P5), north up: 0 = occupied (p >= 0.65), 254 = free (p <= 0.35), 205 = unknown or between.
std::vector<std::uint8_t> encode_pgm(const OccupancyImage& image);

}  // namespace strata::estimator::slam2d
