#include "strata/estimator/slam2d/lidar_slam2d.hpp"

#include "strata/estimator/slam2d/scan_points.hpp"

#include <algorithm>
#include <cmath>

namespace strata::estimator::slam2d {

namespace {

Eigen::Matrix3d sqrt_information(const PoseSigma& sigma) {
  return Eigen::Vector3d(1.0 / sigma.translation_m, 1.0 / sigma.translation_m, 1.0 / sigma.rotation_rad).asDiagonal();
}

bool valid_sigma(const PoseSigma& s) { return s.translation_m > 0.0 && s.rotation_rad > 0.0; }

}  // namespace

core::InitStatus LidarSlam2d::init(const Slam2dConfig& config) {
  if (config.max_scans < 1 || config.max_nodes < 1 || config.max_points_per_scan < 1 || config.max_constraints < 1 ||
      !(config.max_range_m > config.min_range_m) || config.optimize_every_n_nodes < 0 || config.loop_every_n_nodes < 1 ||
      !valid_sigma(config.submap_sigma) || !valid_sigma(config.consecutive_sigma) ||
      !valid_sigma(config.odometry_sigma) || !valid_sigma(config.loop_sigma)) {
    return core::InitError{core::ErrorCode::config_error,
                           "slam2d: capacities must be positive, max_range above min_range, and every sigma positive"};
  }
  config_ = config;
  const double res = config.submaps.resolution_m;
  // A scan touches at most (2 * range / resolution + 2) cells per ray.
  const std::size_t cells_per_ray = static_cast<std::size_t>(2.0 * static_cast<double>(config.max_range_m) / res) + 4;
  STRATA_CHECK(submaps_.init(config.submaps, cells_per_ray * static_cast<std::size_t>(config.max_points_per_scan)));
  const int max_submaps = config.submaps.max_submaps;
  STRATA_CHECK(graph_.init(config.max_nodes + max_submaps, config.max_constraints, config.graph));
  BranchAndBoundConfig search = config.loop_search;
  search.max_points = config.max_points_per_scan;
  STRATA_CHECK(loop_matcher_.init(search, config.submaps.precomputation_depth));

  const std::size_t points = static_cast<std::size_t>(config.max_points_per_scan);
  nodes_.clear();
  nodes_.reserve(static_cast<std::size_t>(config.max_nodes));
  scans_.clear();
  scans_.reserve(static_cast<std::size_t>(config.max_scans));
  node_points_.clear();
  node_points_.reserve(points * static_cast<std::size_t>(config.max_nodes));
  loop_points_.clear();
  loop_points_.reserve(std::min(points, config.loop_min_points * 2) * static_cast<std::size_t>(config.max_nodes));
  for (std::vector<Eigen::Vector2f>* v : {&points_base_, &match_points_, &filter_scratch_, &points_local_}) {
    v->clear();
    v->reserve(points);
  }
  have_pose_ = false;
  have_odom_last_ = false;
  last_node_ = -1;
  nodes_since_optimise_ = 0;
  counters_ = {};
  return core::Ok{};
}

Pose2d LidarSlam2d::T_world_local() const {
  if (last_node_ < 0) return Pose2d{};
  const Node& n = nodes_[static_cast<std::size_t>(last_node_)];
  return graph_.pose(n.graph_index) * n.T_local_base.inverse();
}

bool LidarSlam2d::add_constraint(int from, int to, const Pose2d& T_from_to, const PoseSigma& sigma, bool robust) {
  PoseGraphConstraint2d c;
  c.from = from;
  c.to = to;
  c.T_from_to = T_from_to;
  c.sqrt_information = sqrt_information(sigma);
  c.robust = robust;
  if (!graph_.add_constraint(c)) {
    ++counters_.constraints_dropped;
    return false;
  }
  return true;
}

Slam2dScanResult LidarSlam2d::add_scan(const LaserScanView& scan, const Pose2d* T_odom_base) {
  Slam2dScanResult result;
  ++counters_.scans;
  if (scans_.size() == scans_.capacity() || !std::isfinite(scan.time_s)) {
    ++counters_.scans_dropped;
    return result;
  }
  if (T_odom_base && !(std::isfinite(T_odom_base->x_m) && std::isfinite(T_odom_base->y_m) &&
                       std::isfinite(T_odom_base->yaw_rad))) {
    ++counters_.odometry_rejected;  // matched from the last pose instead
    T_odom_base = nullptr;
  }
  const ScanPointCounts pc =
      scan_to_points(scan, config_.T_base_laser, config_.min_range_m, config_.max_range_m, points_base_);
  counters_.no_return += pc.no_return;
  counters_.out_of_range += pc.out_of_range;
  counters_.non_finite += pc.non_finite;
  if (points_base_.empty()) {
    ++counters_.scans_without_points;
    return result;
  }
  voxel_filter(points_base_, config_.insertion_voxel_m);
  adaptive_voxel_filter(points_base_, config_.match_min_points, config_.match_max_voxel_m, match_points_,
                        filter_scratch_);

  // Predict from odometry (or stand still), then match against the older growing submap.
  Pose2d T_local_predicted = T_local_last_;
  if (T_odom_base && have_odom_last_) T_local_predicted = T_local_last_ * between(T_odom_last_, *T_odom_base);
  Pose2d T_local_base = T_local_predicted;
  const int matching = submaps_.matching_submap();
  if (have_pose_ && matching >= 0) {
    const ProbabilityGrid& grid = submaps_.submap(matching).grid;
    const Pose2d T_local_seed = match_correlative(grid, match_points_, T_local_predicted, config_.local_search).T_grid_scan;
    // As Cartographer: the translation is pulled towards the prediction, the heading towards the search's.
    const Pose2d T_local_prior{T_local_predicted.x_m, T_local_predicted.y_m, T_local_seed.yaw_rad};
    const GridRefinement r = refine_against_grid(grid, match_points_, T_local_prior, T_local_seed, config_.local_matching);
    T_local_base = r.T_grid_scan;
    result.match_covariance = r.covariance;
    result.match_probability = r.mean_probability;
  }
  result.T_local_base = T_local_base;
  result.accepted = true;

  // Motion filter.
  bool make_node = last_node_ < 0;
  if (!make_node) {
    const Node& last = nodes_[static_cast<std::size_t>(last_node_)];
    const Pose2d moved = between(last.T_local_base, T_local_base);
    make_node = moved.translation().norm() >= config_.node_min_distance_m ||
                std::abs(moved.yaw_rad) >= config_.node_min_angle_rad ||
                scan.time_s - last.time_s >= config_.node_max_interval_s;
  }
  if (make_node && nodes_.size() < nodes_.capacity()) {
    add_node(scan.time_s, T_local_base, T_odom_base);
    result.became_node = true;
  }

  Scan& s = scans_.emplace_back();
  s.time_s = scan.time_s;
  s.anchor_node = last_node_;
  s.T_node_base = last_node_ >= 0 ? between(nodes_[static_cast<std::size_t>(last_node_)].T_local_base, T_local_base)
                                  : Pose2d{};
  have_pose_ = true;
  T_local_last_ = T_local_base;
  if (T_odom_base) {
    T_odom_last_ = *T_odom_base;
    have_odom_last_ = true;
  }
  return result;
}

void LidarSlam2d::add_node(double time_s, const Pose2d& T_local_base, const Pose2d* T_odom_base) {
  const Pose2d T_world_local_now = T_world_local();
  const int id = static_cast<int>(nodes_.size());
  Node& n = nodes_.emplace_back();
  n.time_s = time_s;
  n.T_local_base = T_local_base;
  n.has_odometry = T_odom_base != nullptr;
  if (T_odom_base) n.T_odom_base = *T_odom_base;
  n.graph_index = graph_.add_pose(T_world_local_now * T_local_base);
  ++counters_.nodes;

  // Keep the points for loop-closure search and map rendering.
  const std::size_t room = node_points_.capacity() - node_points_.size();
  const std::size_t kept = std::min(room, points_base_.size());
  n.points_begin = node_points_.size();
  node_points_.insert(node_points_.end(), points_base_.begin(), points_base_.begin() + static_cast<std::ptrdiff_t>(kept));
  n.points_end = node_points_.size();
  counters_.node_points_dropped += points_base_.size() - kept;
  adaptive_voxel_filter(points_base_, config_.loop_min_points, config_.loop_max_voxel_m, filter_scratch_, points_local_);
  const std::size_t loop_room = loop_points_.capacity() - loop_points_.size();
  const std::size_t loop_kept = std::min(loop_room, filter_scratch_.size());
  n.loop_points_begin = loop_points_.size();
  loop_points_.insert(loop_points_.end(), filter_scratch_.begin(),
                      filter_scratch_.begin() + static_cast<std::ptrdiff_t>(loop_kept));
  n.loop_points_end = loop_points_.size();
  counters_.node_points_dropped += filter_scratch_.size() - loop_kept;

  // Insert into the growing submaps, in the local frame.
  points_local_.clear();
  for (const Eigen::Vector2f& p : points_base_) points_local_.push_back((T_local_base * p.cast<double>()).cast<float>());
  const Eigen::Vector2d origin = (T_local_base * config_.T_base_laser).translation();
  const SubmapStore::Insertion ins = submaps_.insert(points_local_, origin, id);
  if (!ins.ok) ++counters_.submaps_not_started;
  if (ins.created >= 0) {
    Submap2d& s = submaps_.submap(ins.created);
    s.graph_index = graph_.add_pose(T_world_local_now * s.T_local_submap);
  }
  for (std::size_t k = 0; k < ins.inserted_into; ++k) {
    const Submap2d& s = submaps_.submap(ins.into[k]);
    add_constraint(s.graph_index, n.graph_index, between(s.T_local_submap, T_local_base), config_.submap_sigma, false);
  }
  if (last_node_ >= 0) {
    const Node& prev = nodes_[static_cast<std::size_t>(last_node_)];
    add_constraint(prev.graph_index, n.graph_index, between(prev.T_local_base, T_local_base),
                   config_.consecutive_sigma, false);
    if (prev.has_odometry && n.has_odometry) {
      add_constraint(prev.graph_index, n.graph_index, between(prev.T_odom_base, n.T_odom_base), config_.odometry_sigma,
                     false);
    }
  }
  last_node_ = id;

  if (id % config_.loop_every_n_nodes == 0) search_loop_closures(id);
  ++nodes_since_optimise_;
  if (config_.optimize_every_n_nodes > 0 && nodes_since_optimise_ >= config_.optimize_every_n_nodes) (void)optimise();
}

void LidarSlam2d::search_loop_closures(int node) {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (n.loop_points_end == n.loop_points_begin) return;
  const std::span<const Eigen::Vector2f> points(loop_points_.data() + n.loop_points_begin,
                                                n.loop_points_end - n.loop_points_begin);
  const Pose2d T_world_node = graph_.pose(n.graph_index);
  // Submaps whose precomputed grids are cached go first: consecutive nodes see the same submaps, and
  // visiting them in a fixed order would make the least-recently-used cache miss every time.
  for (const bool cached_pass : {true, false}) {
    for (int id = 0; id < submaps_.submap_count(); ++id) {
      const Submap2d& s = submaps_.submap(id);
      if (!s.searchable || s.last_node + config_.loop_min_node_gap > node) continue;
      if (submaps_.precomputation_cached(id) != cached_pass) continue;
      const Pose2d T_world_submap = graph_.pose(s.graph_index);
      if ((T_world_submap.translation() - T_world_node.translation()).norm() > config_.loop_max_distance_m) continue;
      search_loop_closure(node, id, points, T_world_node, T_world_submap);
    }
  }
}

void LidarSlam2d::search_loop_closure(int node, int submap, std::span<const Eigen::Vector2f> points,
                                      const Pose2d& T_world_node, const Pose2d& T_world_submap) {
  const PrecomputationStack* stack = submaps_.precomputation(submap);
  if (!stack) return;
  const Submap2d& s = submaps_.submap(submap);
  ++counters_.loop_searches;
  const Pose2d T_grid_node_estimate = s.T_local_submap * between(T_world_submap, T_world_node);
  const BranchAndBoundMatch m = loop_matcher_.match(*stack, points, T_grid_node_estimate, config_.loop_min_score);
  counters_.loop_candidates_scored += m.candidates_scored;
  if (!m.found) return;
  const GridRefinement r = refine_against_grid(s.grid, points, m.T_grid_scan, m.T_grid_scan, config_.loop_refinement);
  if (add_constraint(s.graph_index, nodes_[static_cast<std::size_t>(node)].graph_index,
                     s.T_local_submap.inverse() * r.T_grid_scan, config_.loop_sigma, true)) {
    ++counters_.loop_closures;
  }
}

PoseGraphSolveReport LidarSlam2d::optimise() {
  nodes_since_optimise_ = 0;
  ++counters_.optimisations;
  const PoseGraphSolveReport r = graph_.optimize();
  return r;
}

void LidarSlam2d::finish() { (void)optimise(); }

Pose2d LidarSlam2d::scan_pose(int i) const {
  const Scan& s = scans_[static_cast<std::size_t>(i)];
  if (s.anchor_node < 0) return s.T_node_base;
  return node_pose(s.anchor_node) * s.T_node_base;
}

std::span<const Eigen::Vector2f> LidarSlam2d::node_points(int node) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  return {node_points_.data() + n.points_begin, n.points_end - n.points_begin};
}

}  // namespace strata::estimator::slam2d
