#include "strata/estimator/slam2d/grid_refiner.hpp"

#include <Eigen/Cholesky>

#include <cmath>

namespace strata::estimator::slam2d {

namespace {

constexpr double kMaxCost = 1.0 - static_cast<double>(kMinProbability);

double cell_cost(const ProbabilityGrid& grid, int ix, int iy) {
  if (!grid.contains(ix, iy)) return kMaxCost;
  const std::uint16_t c = grid.cell(ix, iy);
  return c == kUnknownCell ? kMaxCost : 1.0 - static_cast<double>(cell_to_probability(c));
}

// Catmull-Rom weights and their derivatives for fraction t in [0, 1) over samples at -1, 0, 1, 2.
void catmull_rom(double t, double w[4], double dw[4]) {
  const double t2 = t * t;
  const double t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
  dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
  dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

}  // namespace

double correspondence_cost(const ProbabilityGrid& grid, const Eigen::Vector2d& point_m, Eigen::Vector2d* gradient) {
  const GridLimits& g = grid.limits();
  // Continuous coordinates with cell centres on integers.
  const double u = (point_m.x() - g.min_x_m) / g.resolution_m - 0.5;
  const double v = (point_m.y() - g.min_y_m) / g.resolution_m - 0.5;
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  if (!std::isfinite(fu) || !std::isfinite(fv) || std::abs(fu) > 1e8 || std::abs(fv) > 1e8) {
    if (gradient) gradient->setZero();
    return kMaxCost;
  }
  const int iu = static_cast<int>(fu);
  const int iv = static_cast<int>(fv);
  double wu[4], dwu[4], wv[4], dwv[4];
  catmull_rom(u - fu, wu, dwu);
  catmull_rom(v - fv, wv, dwv);
  double value = 0.0, du = 0.0, dv = 0.0;
  for (int j = 0; j < 4; ++j) {
    double row = 0.0, row_du = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double c = cell_cost(grid, iu - 1 + i, iv - 1 + j);
      row += wu[i] * c;
      row_du += dwu[i] * c;
    }
    value += wv[j] * row;
    du += wv[j] * row_du;
    dv += dwv[j] * row;
  }
  if (gradient) *gradient = Eigen::Vector2d(du, dv) / g.resolution_m;
  return value;
}

namespace {

struct Linearisation {
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d JtJ_occupied = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
  double cost = 0.0;
  double sum_probability = 0.0;
};

Linearisation linearise(const ProbabilityGrid& grid, std::span<const Eigen::Vector2f> points, const Pose2d& T,
                        const Pose2d& prior, const GridRefinerConfig& config, bool with_jacobian) {
  Linearisation l;
  const double c = std::cos(T.yaw_rad);
  const double s = std::sin(T.yaw_rad);
  const double w = config.occupied_space_weight / std::sqrt(static_cast<double>(points.size()));
  for (const Eigen::Vector2f& pf : points) {
    const Eigen::Vector2d p = pf.cast<double>();
    const Eigen::Vector2d q(T.x_m + c * p.x() - s * p.y(), T.y_m + s * p.x() + c * p.y());
    Eigen::Vector2d grad;
    const double cost = correspondence_cost(grid, q, with_jacobian ? &grad : nullptr);
    l.sum_probability += 1.0 - cost;
    const double r = w * cost;
    l.cost += 0.5 * r * r;
    if (!with_jacobian) continue;
    // d q / d yaw = (-s px - c py, c px - s py)
    const Eigen::Vector3d J(w * grad.x(), w * grad.y(), w * (grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y())));
    l.JtJ_occupied += J * J.transpose();
    l.Jtr += J * r;
  }
  l.JtJ = l.JtJ_occupied;
  const double tw = config.translation_weight;
  const double rw = config.rotation_weight;
  const Eigen::Vector3d prior_residual(tw * (T.x_m - prior.x_m), tw * (T.y_m - prior.y_m),
                                       rw * wrap_angle_rad(T.yaw_rad - prior.yaw_rad));
  l.cost += 0.5 * prior_residual.squaredNorm();
  if (with_jacobian) {
    l.JtJ += Eigen::Vector3d(tw * tw, tw * tw, rw * rw).asDiagonal();
    l.Jtr += Eigen::Vector3d(tw, tw, rw).cwiseProduct(prior_residual);
  }
  return l;
}

}  // namespace

GridRefinement refine_against_grid(const ProbabilityGrid& grid, std::span<const Eigen::Vector2f> points,
                                   const Pose2d& T_grid_prior, const Pose2d& T_grid_initial,
                                   const GridRefinerConfig& config) {
  GridRefinement out;
  out.T_grid_scan = T_grid_initial;
  if (points.empty()) return out;
  Pose2d T = T_grid_initial;
  Linearisation l = linearise(grid, points, T, T_grid_prior, config, true);
  double lambda = 1e-4;
  for (int it = 0; it < config.max_iterations; ++it) {
    out.iterations = it + 1;
    Eigen::Matrix3d A = l.JtJ;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = A.ldlt().solve(-l.Jtr);
    if (!step.allFinite()) break;
    const Pose2d candidate{T.x_m + step.x(), T.y_m + step.y(), wrap_angle_rad(T.yaw_rad + step.z())};
    const Linearisation lc = linearise(grid, points, candidate, T_grid_prior, config, true);
    if (lc.cost < l.cost) {
      const double decrease = l.cost - lc.cost;
      T = candidate;
      l = lc;
      lambda = std::max(lambda * 0.3, 1e-9);
      if (decrease < 1e-10 * (1.0 + l.cost) || step.head<2>().norm() < 1e-6) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) break;
    }
  }
  out.T_grid_scan = T;
  out.cost = l.cost;
  out.mean_probability = l.sum_probability / static_cast<double>(points.size());
  const Eigen::Matrix3d info = l.JtJ_occupied + Eigen::Matrix3d::Identity() * 1e-9;
  out.covariance = info.ldlt().solve(Eigen::Matrix3d::Identity());
  return out;
}

}  // namespace strata::estimator::slam2d
