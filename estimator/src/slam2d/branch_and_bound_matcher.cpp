#include "strata/estimator/slam2d/branch_and_bound_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace strata::estimator::slam2d {

core::InitStatus BranchAndBoundMatcher::init(const BranchAndBoundConfig& config, int depth) {
  if (depth < 1 || depth > 10 || config.max_angles < 1 || config.max_points < 1 || !(config.linear_window_m >= 0.0) ||
      !(config.angular_window_rad >= 0.0)) {
    return core::InitError{core::ErrorCode::config_error,
                           "slam2d: branch-and-bound matcher needs depth 1..10, positive capacities and windows"};
  }
  config_ = config;
  depth_ = depth;
  discrete_.assign(static_cast<std::size_t>(config.max_angles) * static_cast<std::size_t>(config.max_points),
                   Eigen::Vector2i::Zero());
  children_.assign(static_cast<std::size_t>(4 * depth), Candidate{});
  // Top-level candidates: every angle times the coarse translations; the resolution is only known per
  // grid, so size for the finest sensible one (1 cm).
  const int cells = static_cast<int>(std::ceil(config.linear_window_m / 0.01));
  const int per_axis = 2 * cells / (1 << (depth - 1)) + 2;
  top_.assign(static_cast<std::size_t>(config.max_angles) * static_cast<std::size_t>(per_axis * per_axis), Candidate{});
  return core::Ok{};
}

std::uint32_t BranchAndBoundMatcher::score(const PrecomputationStack& stack, int h, const Candidate& c) const {
  std::uint32_t sum = 0;
  const Eigen::Vector2i* cells = discrete_.data() + static_cast<std::size_t>(c.angle) * static_cast<std::size_t>(points_);
  for (int j = 0; j < points_; ++j) sum += stack.value(h, cells[j].x() + c.x, cells[j].y() + c.y);
  return sum;
}

void BranchAndBoundMatcher::search(const PrecomputationStack& stack, int h, Candidate* candidates, int count,
                                   Candidate& best, std::uint64_t& scored) {
  for (int i = 0; i < count; ++i) {
    const Candidate& c = candidates[i];
    if (c.score <= best.score) return;  // sorted: nothing further can beat the best
    if (h == 0) {
      best = c;
      continue;
    }
    // Split into the (up to) four children one level finer, inside the linear window.
    Candidate* kids = children_.data() + 4 * (h - 1);
    int n = 0;
    const int step = 1 << (h - 1);
    for (int dx = 0; dx <= step; dx += step) {
      if (c.x + dx > linear_cells_) continue;
      for (int dy = 0; dy <= step; dy += step) {
        if (c.y + dy > linear_cells_) continue;
        Candidate k{c.angle, c.x + dx, c.y + dy, 0};
        k.score = score(stack, h - 1, k);
        ++scored;
        kids[n++] = k;
      }
    }
    std::sort(kids, kids + n, [](const Candidate& a, const Candidate& b) {
      if (a.score != b.score) return a.score > b.score;
      if (a.angle != b.angle) return a.angle < b.angle;
      return a.x != b.x ? a.x < b.x : a.y < b.y;
    });
    search(stack, h - 1, kids, n, best, scored);
  }
}

BranchAndBoundMatch BranchAndBoundMatcher::match(const PrecomputationStack& stack, std::span<const Eigen::Vector2f> points,
                                                 const Pose2d& T_grid_initial, float min_score) {
  BranchAndBoundMatch out;
  out.T_grid_scan = T_grid_initial;
  const int n = static_cast<int>(std::min<std::size_t>(points.size(), static_cast<std::size_t>(config_.max_points)));
  const int depth = std::min(depth_, stack.depth());
  if (n == 0 || depth < 1) return out;
  points_ = n;
  const GridLimits& g = stack.limits();
  const double res = g.resolution_m;

  // Angular step: the farthest point moves by about one cell (Hess et al. 2016, eq. 7).
  double max_range = 0.0;
  for (int j = 0; j < n; ++j) max_range = std::max(max_range, static_cast<double>(points[static_cast<std::size_t>(j)].norm()));
  double angle_step = max_range > res ? std::acos(1.0 - res * res / (2.0 * max_range * max_range)) : 0.1;
  int half_angles = static_cast<int>(std::ceil(config_.angular_window_rad / angle_step));
  if (2 * half_angles + 1 > config_.max_angles) {
    half_angles = (config_.max_angles - 1) / 2;
    angle_step = half_angles > 0 ? config_.angular_window_rad / half_angles : 0.0;
  }
  const int angles = 2 * half_angles + 1;

  linear_cells_ = static_cast<int>(std::ceil(config_.linear_window_m / res));
  // Discretise: each rotated scan placed at the initial translation, as grid cells.
  for (int a = 0; a < angles; ++a) {
    const double yaw = T_grid_initial.yaw_rad + (a - half_angles) * angle_step;
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    Eigen::Vector2i* cells = discrete_.data() + static_cast<std::size_t>(a) * static_cast<std::size_t>(n);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2f& p = points[static_cast<std::size_t>(j)];
      const double x = T_grid_initial.x_m + c * static_cast<double>(p.x()) - s * static_cast<double>(p.y());
      const double y = T_grid_initial.y_m + s * static_cast<double>(p.x()) + c * static_cast<double>(p.y());
      cells[j] = Eigen::Vector2i(static_cast<int>(std::floor((x - g.min_x_m) / res)),
                                 static_cast<int>(std::floor((y - g.min_y_m) / res)));
    }
  }

  // Top level: translations every 2^(depth-1) cells across the window.
  const int top = depth - 1;
  const int stride = 1 << top;
  std::size_t count = 0;
  for (int a = 0; a < angles; ++a) {
    for (int x = -linear_cells_; x <= linear_cells_; x += stride) {
      for (int y = -linear_cells_; y <= linear_cells_; y += stride) {
        if (count == top_.size()) break;
        Candidate c{a, x, y, 0};
        c.score = score(stack, top, c);
        top_[count++] = c;
      }
    }
  }
  out.candidates_scored = count;
  std::sort(top_.begin(), top_.begin() + static_cast<std::ptrdiff_t>(count), [](const Candidate& a, const Candidate& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.angle != b.angle) return a.angle < b.angle;
    return a.x != b.x ? a.x < b.x : a.y < b.y;
  });
  // The minimum score in the lattice's units: 0 per point at kMinProbability, 255 at kMaxProbability.
  const float min_fraction = std::clamp((min_score - kMinProbability) / (kMaxProbability - kMinProbability), 0.0F, 1.0F);
  Candidate best{0, 0, 0, static_cast<std::uint32_t>(min_fraction * 255.0F * static_cast<float>(n))};
  const std::uint32_t threshold = best.score;
  search(stack, top, top_.data(), static_cast<int>(count), best, out.candidates_scored);
  if (best.score <= threshold) return out;
  out.found = true;
  out.score = kMinProbability +
              (kMaxProbability - kMinProbability) * static_cast<float>(best.score) / (255.0F * static_cast<float>(n));
  out.T_grid_scan = Pose2d{T_grid_initial.x_m + best.x * res, T_grid_initial.y_m + best.y * res,
                           wrap_angle_rad(T_grid_initial.yaw_rad + (best.angle - half_angles) * angle_step)};
  return out;
}

}  // namespace strata::estimator::slam2d
