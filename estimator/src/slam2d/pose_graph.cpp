#include "strata/estimator/slam2d/pose_graph.hpp"

#include "strata/estimator/slam2d/relative_pose_error.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>

namespace strata::estimator::slam2d {

namespace {

core::InitError config_error(const std::string& what) {
  return core::InitError{core::ErrorCode::config_error, "slam2d pose graph: " + what};
}

bool finite(const Pose2d& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad); }

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// The value slots of H's upper triangle, stored column by column in 3x3 blocks: column 3J+c holds the
// off-diagonal blocks (I < J) in increasing I, three rows each, then rows 3J..3J+c of the diagonal block.
void add_diagonal_block(double* values, const int* outer, int block, const Eigen::Matrix3d& m) {
  for (int c = 0; c < 3; ++c) {
    const int last = outer[3 * block + c + 1] - 1;  // the diagonal entry (3J+c, 3J+c)
    for (int r = 0; r <= c; ++r) values[last - c + r] += m(r, c);
  }
}

void add_off_diagonal_block(double* values, const int* outer, int column_block, int rank, const Eigen::Matrix3d& m) {
  for (int c = 0; c < 3; ++c) {
    const int first = outer[3 * column_block + c] + 3 * rank;
    for (int r = 0; r < 3; ++r) values[first + r] += m(r, c);
  }
}

}  // namespace

core::InitStatus PoseGraph2d::init(int max_poses, int max_constraints, const PoseGraphConfig& config) {
  if (max_poses < 1) return config_error("max_poses must be positive (got " + std::to_string(max_poses) + ")");
  if (max_constraints < 0) {
    return config_error("max_constraints must not be negative (got " + std::to_string(max_constraints) + ")");
  }
  // Eigen's int indices must reach every entry of the upper triangle: 6 per pose, 9 per constraint.
  if (6 * static_cast<std::int64_t>(max_poses) + 9 * static_cast<std::int64_t>(max_constraints) > INT_MAX) {
    return config_error("max_poses and max_constraints exceed the 32-bit index range of the sparse solver");
  }
  if (config.max_iterations < 1) {
    return config_error("max_iterations must be positive (got " + std::to_string(config.max_iterations) + ")");
  }
  if (!positive_finite(config.huber_scale)) return config_error("huber_scale must be positive and finite");
  if (!positive_finite(config.initial_lambda) || !positive_finite(config.max_lambda) ||
      config.max_lambda < config.initial_lambda) {
    return config_error("initial_lambda and max_lambda must be positive, finite and ordered");
  }
  if (!positive_finite(config.min_diagonal)) return config_error("min_diagonal must be positive and finite");
  if (!(config.min_relative_decrease >= 0.0 && config.min_relative_decrease < 1.0)) {
    return config_error("min_relative_decrease must be within [0, 1)");
  }
  if (!(config.function_tolerance >= 0.0 && config.parameter_tolerance >= 0.0 && config.gradient_tolerance >= 0.0) ||
      !std::isfinite(config.function_tolerance + config.parameter_tolerance + config.gradient_tolerance)) {
    return config_error("tolerances must be finite and not negative");
  }
  config_ = config;
  max_poses_ = max_poses;
  max_constraints_ = max_constraints;
  pose_count_ = 0;
  constraint_count_ = 0;
  const auto poses = static_cast<std::size_t>(max_poses);
  const auto constraints = static_cast<std::size_t>(max_constraints);
  poses_.assign(poses, Pose2d{});
  trial_poses_.assign(poses, Pose2d{});
  fixed_.assign(poses, 0);
  variable_of_pose_.assign(poses, -1);
  scratch_order_.assign(poses, 0);
  constraints_.assign(constraints, PoseGraphConstraint2d{});
  weight_.assign(constraints, 1.0);
  trial_weight_.assign(constraints, 1.0);
  block_rank_.assign(constraints, -1);
  links_.clear();
  links_.reserve(poses + constraints);
  counters_ = PoseGraphCounters{};
  pattern_dirty_ = true;
  variable_count_ = 0;
  return core::Ok{};
}

int PoseGraph2d::add_pose(const Pose2d& initial) {
  if (!finite(initial)) {
    ++counters_.poses_rejected_non_finite;
    return -1;
  }
  if (pose_count_ >= max_poses_) {
    ++counters_.poses_rejected_full;
    return -1;
  }
  const int index = pose_count_++;
  poses_[static_cast<std::size_t>(index)] = initial;
  fixed_[static_cast<std::size_t>(index)] = index == 0 ? 1 : 0;  // the gauge
  pattern_dirty_ = true;
  return index;
}

bool PoseGraph2d::add_constraint(const PoseGraphConstraint2d& constraint) {
  if (constraint.from < 0 || constraint.from >= pose_count_ || constraint.to < 0 || constraint.to >= pose_count_ ||
      constraint.from == constraint.to) {
    ++counters_.constraints_rejected_bad_index;
    return false;
  }
  if (!finite(constraint.T_from_to) || !constraint.sqrt_information.allFinite()) {
    ++counters_.constraints_rejected_non_finite;
    return false;
  }
  if (constraint_count_ >= max_constraints_) {
    ++counters_.constraints_rejected_full;
    return false;
  }
  const auto index = static_cast<std::size_t>(constraint_count_++);
  constraints_[index] = constraint;
  weight_[index] = 1.0;
  pattern_dirty_ = true;
  return true;
}

bool PoseGraph2d::set_fixed(int pose, bool fixed) {
  if (pose < 0 || pose >= pose_count_) {
    ++counters_.bad_pose_calls;
    return false;
  }
  const std::uint8_t value = fixed ? 1 : 0;
  if (fixed_[static_cast<std::size_t>(pose)] != value) {
    fixed_[static_cast<std::size_t>(pose)] = value;
    pattern_dirty_ = true;
  }
  return true;
}

bool PoseGraph2d::set_pose(int pose, const Pose2d& T_world_pose) {
  if (pose < 0 || pose >= pose_count_ || !finite(T_world_pose)) {
    ++counters_.bad_pose_calls;
    return false;
  }
  poses_[static_cast<std::size_t>(pose)] = T_world_pose;
  return true;
}

void PoseGraph2d::rebuild_pattern() {
  // Free poses numbered in pose order, then reordered by AMD on the graph of their blocks.
  int n = 0;
  for (int p = 0; p < pose_count_; ++p) {
    variable_of_pose_[static_cast<std::size_t>(p)] = fixed_[static_cast<std::size_t>(p)] ? -1 : n++;
  }
  variable_count_ = n;
  if (n == 0) return;
  // Eigen's AMD takes a node without a diagonal entry for a dense one and orders it last, so the
  // pattern it sees has the diagonal; the stored one has only the blocks off it.
  const auto collect_links = [this, n](bool with_diagonal) {
    links_.clear();
    if (with_diagonal) {
      for (int v = 0; v < n; ++v) links_.emplace_back(v, v, 1.0);
    }
    for (int k = 0; k < constraint_count_; ++k) {
      const PoseGraphConstraint2d& c = constraints_[static_cast<std::size_t>(k)];
      const int a = variable_of_pose_[static_cast<std::size_t>(c.from)];
      const int b = variable_of_pose_[static_cast<std::size_t>(c.to)];
      if (a >= 0 && b >= 0) links_.emplace_back(std::min(a, b), std::max(a, b), 1.0);
    }
  };
  collect_links(true);
  SparseMatrix blocks(n, n);
  blocks.setFromTriplets(links_.begin(), links_.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;  // elimination position -> variable
  Eigen::AMDOrdering<int> amd;
  amd(blocks.selfadjointView<Eigen::Upper>(), order);
  for (int k = 0; k < n; ++k) scratch_order_[static_cast<std::size_t>(order.indices()[k])] = k;
  for (int p = 0; p < pose_count_; ++p) {
    int& v = variable_of_pose_[static_cast<std::size_t>(p)];
    if (v >= 0) v = scratch_order_[static_cast<std::size_t>(v)];
  }

  // The block pattern in elimination order (duplicates merged, rows sorted), and each constraint's slot.
  collect_links(false);
  blocks.setFromTriplets(links_.begin(), links_.end());
  const int* block_outer = blocks.outerIndexPtr();
  const int* block_inner = blocks.innerIndexPtr();
  for (int k = 0; k < constraint_count_; ++k) {
    const PoseGraphConstraint2d& c = constraints_[static_cast<std::size_t>(k)];
    const int a = variable_of_pose_[static_cast<std::size_t>(c.from)];
    const int b = variable_of_pose_[static_cast<std::size_t>(c.to)];
    int& rank = block_rank_[static_cast<std::size_t>(k)];
    rank = -1;
    if (a < 0 || b < 0) continue;
    const int column = std::max(a, b);
    const int* begin = block_inner + block_outer[column];
    rank = static_cast<int>(std::lower_bound(begin, block_inner + block_outer[column + 1], std::min(a, b)) - begin);
  }

  // The scalar upper triangle: 9 entries per off-diagonal block, 6 per diagonal block.
  const int dimension = 3 * n;
  normal_.resize(dimension, dimension);
  normal_.resizeNonZeros(9 * static_cast<int>(blocks.nonZeros()) + 6 * n);
  int* outer = normal_.outerIndexPtr();
  int* inner = normal_.innerIndexPtr();
  int position = 0;
  for (int column = 0; column < n; ++column) {
    for (int c = 0; c < 3; ++c) {
      outer[3 * column + c] = position;
      for (int i = block_outer[column]; i < block_outer[column + 1]; ++i) {
        for (int r = 0; r < 3; ++r) inner[position++] = 3 * block_inner[i] + r;
      }
      for (int r = 0; r <= c; ++r) inner[position++] = 3 * column + r;
    }
  }
  outer[dimension] = position;
  std::fill(normal_.valuePtr(), normal_.valuePtr() + position, 0.0);
  solver_.analyzePattern(normal_);
  diagonal_.resize(dimension);
  negative_gradient_.resize(dimension);
  step_.resize(dimension);
  pattern_dirty_ = false;
}

double PoseGraph2d::huber_weight(double squared_norm) const {
  const double scale = config_.huber_scale;
  return squared_norm <= scale * scale ? 1.0 : scale / std::sqrt(squared_norm);
}

double PoseGraph2d::loss(double squared_norm, bool robust) const {
  const double scale = config_.huber_scale;
  if (!robust || squared_norm <= scale * scale) return squared_norm;
  return 2.0 * scale * std::sqrt(squared_norm) - scale * scale;
}

double PoseGraph2d::evaluate(const std::vector<Pose2d>& poses, std::vector<double>& weights) const {
  double cost = 0.0;
  for (int k = 0; k < constraint_count_; ++k) {
    const PoseGraphConstraint2d& c = constraints_[static_cast<std::size_t>(k)];
    const RelativePoseError2d e = relative_pose_error(poses[static_cast<std::size_t>(c.from)],
                                                      poses[static_cast<std::size_t>(c.to)], c.T_from_to);
    const double squared_norm = (c.sqrt_information * e.error).squaredNorm();
    weights[static_cast<std::size_t>(k)] = c.robust ? huber_weight(squared_norm) : 1.0;
    cost += 0.5 * loss(squared_norm, c.robust);
  }
  return cost;
}

double PoseGraph2d::linearize() {
  double* values = normal_.valuePtr();
  const int* outer = normal_.outerIndexPtr();
  std::fill(values, values + normal_.nonZeros(), 0.0);
  negative_gradient_.setZero();
  double cost = 0.0;
  for (int k = 0; k < constraint_count_; ++k) {
    const auto index = static_cast<std::size_t>(k);
    const PoseGraphConstraint2d& c = constraints_[index];
    const RelativePoseError2d e = relative_pose_error(poses_[static_cast<std::size_t>(c.from)],
                                                      poses_[static_cast<std::size_t>(c.to)], c.T_from_to);
    const Eigen::Vector3d r = c.sqrt_information * e.error;
    const double squared_norm = r.squaredNorm();
    const double w = c.robust ? huber_weight(squared_norm) : 1.0;
    weight_[index] = w;
    cost += 0.5 * loss(squared_norm, c.robust);
    const int a = variable_of_pose_[static_cast<std::size_t>(c.from)];
    const int b = variable_of_pose_[static_cast<std::size_t>(c.to)];
    const Eigen::Matrix3d j_from = c.sqrt_information * e.d_error_d_from;
    const Eigen::Matrix3d j_to = c.sqrt_information * e.d_error_d_to;
    if (a >= 0) {
      add_diagonal_block(values, outer, a, w * j_from.transpose() * j_from);
      negative_gradient_.segment<3>(3 * a) -= w * j_from.transpose() * r;
    }
    if (b >= 0) {
      add_diagonal_block(values, outer, b, w * j_to.transpose() * j_to);
      negative_gradient_.segment<3>(3 * b) -= w * j_to.transpose() * r;
    }
    if (a >= 0 && b >= 0) {
      const int rank = block_rank_[index];
      if (a < b) {
        add_off_diagonal_block(values, outer, b, rank, w * j_from.transpose() * j_to);
      } else {
        add_off_diagonal_block(values, outer, a, rank, w * j_to.transpose() * j_from);
      }
    }
  }
  for (int i = 0; i < 3 * variable_count_; ++i) diagonal_[i] = values[outer[i + 1] - 1];
  return cost;
}

void PoseGraph2d::set_damping(double lambda) {
  double* values = normal_.valuePtr();
  const int* outer = normal_.outerIndexPtr();
  for (int i = 0; i < 3 * variable_count_; ++i) {
    values[outer[i + 1] - 1] = diagonal_[i] + lambda * std::max(diagonal_[i], config_.min_diagonal);
  }
}

PoseGraphSolveReport PoseGraph2d::optimize() {
  PoseGraphSolveReport report;
  if (pattern_dirty_) {
    rebuild_pattern();
    report.pattern_rebuilt = true;
  }
  double cost = 0.0;
  if (variable_count_ == 0) {
    cost = evaluate(poses_, weight_);
    report.converged = true;
  } else {
    cost = linearize();
  }
  report.initial_cost = cost;
  double lambda = config_.initial_lambda;
  double lambda_growth = 2.0;
  bool linearized = true;
  const auto reject = [&] {
    lambda *= lambda_growth;
    lambda_growth *= 2.0;
    return lambda > config_.max_lambda;
  };
  while (!report.converged && report.iterations < config_.max_iterations) {
    if (!linearized) {
      linearize();
      linearized = true;
    }
    if (cost == 0.0 || negative_gradient_.lpNorm<Eigen::Infinity>() <= config_.gradient_tolerance) {
      report.converged = true;
      break;
    }
    set_damping(lambda);
    ++report.iterations;
    solver_.factorize(normal_);
    if (solver_.info() != Eigen::Success) {
      ++report.factorization_failures;
      if (reject()) break;
      continue;
    }
    report.factor_nonzeros = solver_.matrixL().nestedExpression().nonZeros();
    step_ = solver_.solve(negative_gradient_);
    double step_squared = 0.0;
    double state_squared = 0.0;
    for (int p = 0; p < pose_count_; ++p) {
      const Pose2d& now = poses_[static_cast<std::size_t>(p)];
      Pose2d& trial = trial_poses_[static_cast<std::size_t>(p)];
      const int v = variable_of_pose_[static_cast<std::size_t>(p)];
      if (v < 0) {
        trial = now;
        continue;
      }
      const Eigen::Vector3d d = step_.segment<3>(3 * v);
      trial = Pose2d{now.x_m + d.x(), now.y_m + d.y(), wrap_angle_rad(now.yaw_rad + d.z())};
      step_squared += d.squaredNorm();
      state_squared += now.x_m * now.x_m + now.y_m * now.y_m + now.yaw_rad * now.yaw_rad;
    }
    const double tolerance = config_.parameter_tolerance;
    if (std::sqrt(step_squared) <= tolerance * (std::sqrt(state_squared) + tolerance)) {
      report.converged = true;
      break;
    }
    const double trial_cost = evaluate(trial_poses_, trial_weight_);
    // The decrease the damped quadratic model promises: 0.5 * step . (lambda * D * step - g).
    double predicted = 0.0;
    for (int i = 0; i < 3 * variable_count_; ++i) {
      predicted += step_[i] * (lambda * std::max(diagonal_[i], config_.min_diagonal) * step_[i] + negative_gradient_[i]);
    }
    predicted *= 0.5;
    const double decrease = cost - trial_cost;
    const double ratio = decrease / predicted;
    if (std::isfinite(trial_cost) && predicted > 0.0 && ratio > config_.min_relative_decrease) {
      std::copy(trial_poses_.begin(), trial_poses_.begin() + pose_count_, poses_.begin());
      std::swap(weight_, trial_weight_);
      ++report.accepted_steps;
      const double previous_cost = cost;
      cost = trial_cost;
      linearized = false;
      const double shrink = 1.0 - std::pow(2.0 * ratio - 1.0, 3);
      lambda *= std::max(1.0 / 3.0, shrink);
      lambda_growth = 2.0;
      if (decrease <= config_.function_tolerance * previous_cost) report.converged = true;
    } else {
      ++report.rejected_steps;
      if (reject()) break;
    }
  }
  report.final_cost = cost;
  for (int k = 0; k < constraint_count_; ++k) {
    const auto index = static_cast<std::size_t>(k);
    if (constraints_[index].robust && weight_[index] < 1.0) ++report.downweighted_constraints;
  }
  return report;
}

}  // namespace strata::estimator::slam2d
