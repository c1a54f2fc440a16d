#include "strata/estimator/slam2d/correlative_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace strata::estimator::slam2d {

namespace {
constexpr int kMaxOffsetCells = 10;  // the window is clamped to +-10 cells
constexpr int kSide = 2 * kMaxOffsetCells + 1;
}  // namespace

CorrelativeMatch match_correlative(const ProbabilityGrid& grid, std::span<const Eigen::Vector2f> points,
                                   const Pose2d& T_grid_predicted, const CorrelativeMatcherConfig& config) {
  CorrelativeMatch best;
  best.T_grid_scan = T_grid_predicted;
  if (points.empty() || !(config.linear_window_m > 0.0)) return best;
  const GridLimits& g = grid.limits();
  const double res = g.resolution_m;
  const int cells = std::min(kMaxOffsetCells, static_cast<int>(std::ceil(config.linear_window_m / res)));
  const double step_range = std::max(config.step_range_m, 2.0 * res);
  const double angle_step = std::acos(1.0 - res * res / (2.0 * step_range * step_range));
  const int half_angles = static_cast<int>(std::ceil(config.angular_window_rad / angle_step));
  const double inverse_points = 1.0 / static_cast<double>(points.size());
  std::array<double, kSide * kSide> sums{};
  for (int a = -half_angles; a <= half_angles; ++a) {
    const double dyaw = a * angle_step;
    const double yaw = T_grid_predicted.yaw_rad + dyaw;
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    std::fill(sums.begin(), sums.end(), 0.0);
    for (const Eigen::Vector2f& p : points) {
      const double x = T_grid_predicted.x_m + c * static_cast<double>(p.x()) - s * static_cast<double>(p.y());
      const double y = T_grid_predicted.y_m + s * static_cast<double>(p.x()) + c * static_cast<double>(p.y());
      const int ix = static_cast<int>(std::floor((x - g.min_x_m) / res));
      const int iy = static_cast<int>(std::floor((y - g.min_y_m) / res));
      for (int dy = -cells; dy <= cells; ++dy) {
        double* row = sums.data() + (dy + kMaxOffsetCells) * kSide + kMaxOffsetCells;
        for (int dx = -cells; dx <= cells; ++dx) {
          const std::uint16_t v = grid.contains(ix + dx, iy + dy) ? grid.cell(ix + dx, iy + dy) : kUnknownCell;
          row[dx] += v == kUnknownCell ? static_cast<double>(kMinProbability) : static_cast<double>(cell_to_probability(v));
        }
      }
    }
    for (int dy = -cells; dy <= cells; ++dy) {
      for (int dx = -cells; dx <= cells; ++dx) {
        const double tx = dx * res, ty = dy * res;
        const double score = sums[static_cast<std::size_t>((dy + kMaxOffsetCells) * kSide + dx + kMaxOffsetCells)] *
                             inverse_points *
                             std::exp(-(config.translation_cost_weight * (tx * tx + ty * ty) +
                                        config.rotation_cost_weight * dyaw * dyaw));
        ++best.candidates;
        if (score > best.score) {
          best.score = score;
          best.T_grid_scan = Pose2d{T_grid_predicted.x_m + tx, T_grid_predicted.y_m + ty, wrap_angle_rad(yaw)};
        }
      }
    }
  }
  return best;
}

}  // namespace strata::estimator::slam2d
