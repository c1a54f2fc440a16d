#pragma once
// Scan-to-grid refinement: Gauss-Newton with Levenberg damping on the occupied-space cost of Hess et al.
// 2016, sum_i (w_occ / sqrt(N) * (1 - P(T p_i)))^2 with P interpolated bicubically (Catmull-Rom), plus
// pulls towards the prior translation and yaw. Unknown and off-grid cells cost as much as free ones.
#include "strata/estimator/slam2d/pose2d.hpp"
#include "strata/estimator/slam2d/probability_grid.hpp"

#include <Eigen/Core>

#include <span>

namespace strata::estimator::slam2d {

struct GridRefinerConfig {
  double occupied_space_weight = 1.0;
  // Pulls per metre and per radian from the prior (odometry's prediction). Cartographer's defaults are
  // 10 and 40; on the Freiburg logs 5 and 5 halve the rotational error (docs/lidar-slam.md).
  double translation_weight = 5.0;
  double rotation_weight = 5.0;
  int max_iterations = 20;
};

struct GridRefinement {
  Pose2d T_grid_scan;                // refined pose of the points' frame in the grid's frame
  double cost = 0.0;                 // final cost (half the sum of squared residuals)
  double mean_probability = 0.0;     // mean interpolated P at the refined pose: the match quality
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // (J^T J)^-1 of the occupied-space part
  int iterations = 0;
};

// The grid's interpolated correspondence cost 1 - P at a point and its gradient (per metre).
double correspondence_cost(const ProbabilityGrid& grid, const Eigen::Vector2d& point_m, Eigen::Vector2d* gradient);

GridRefinement refine_against_grid(const ProbabilityGrid& grid, std::span<const Eigen::Vector2f> points,
                                   const Pose2d& T_grid_prior, const Pose2d& T_grid_initial,
                                   const GridRefinerConfig& config);

}  // namespace strata::estimator::slam2d
