#pragma once
// Real-time correlative scan matching (Olson 2009; Cartographer's online matcher): every rotation and
// cell offset in a small window around the prediction is scored against the grid directly, and the
// best, discounted for its distance from the prediction, seeds the Gauss-Newton refinement. It catches
// what a gradient method misses when odometry is off by more than a few cells or degrees (fast turns).
// No storage: cost is points x rotations x offsets lookups.
#include "strata/estimator/slam2d/pose2d.hpp"
#include "strata/estimator/slam2d/probability_grid.hpp"

#include <Eigen/Core>

#include <span>

namespace strata::estimator::slam2d {

struct CorrelativeMatcherConfig {
  double linear_window_m = 0.1;      // half-width; 0 turns the matcher off
  double angular_window_rad = 0.35;  // half-width (20 degrees)
  // Candidates score mean P * exp(-(w_t |dt|^2 + w_r dyaw^2)) (metres, radians): 10 cm off costs 2 %,
  // 10 degrees 26 %, so that a symmetric corridor does not let the search wander (with Cartographer's
  // 0.1 and 0.1 the synthetic ring corridor's test map broke by 0.9 m).
  double translation_cost_weight = 2.0;
  double rotation_cost_weight = 10.0;
  // The angular step moves a point at this range by one cell (farther points by a little more).
  double step_range_m = 15.0;
};

struct CorrelativeMatch {
  Pose2d T_grid_scan;
  double score = 0.0;
  int candidates = 0;
};

CorrelativeMatch match_correlative(const ProbabilityGrid& grid, std::span<const Eigen::Vector2f> points,
                                   const Pose2d& T_grid_predicted, const CorrelativeMatcherConfig& config);

}  // namespace strata::estimator::slam2d
