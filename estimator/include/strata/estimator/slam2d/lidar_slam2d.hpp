#pragma once
// Planar lidar SLAM in the manner of Hess et al. 2016 (Cartographer), in fixed memory:
//  - local: each scan is matched against the older growing submap (Gauss-Newton on the smoothed grid,
//    pulled towards the motion prediction from odometry), and scans that moved enough are inserted into
//    the growing submaps as nodes;
//  - global: nodes and submaps are poses in a graph with the local matches as constraints, plus the
//    relative motion of consecutive nodes (from the matches and from odometry) and loop closures found by
//    branch-and-bound search of older submaps near the node, verified by score and refined; the graph
//    is optimised every few nodes and at the end.
// Frames: base = the vehicle, laser = the sensor (T_base_laser from the mount), local = where the scan
// matcher integrates, world = the optimised frame. Every scan gets a pose: scans that were not inserted
// ride on the last node before them.
#include "strata/core/status.hpp"
#include "strata/estimator/slam2d/branch_and_bound_matcher.hpp"
#include "strata/estimator/slam2d/correlative_matcher.hpp"
#include "strata/estimator/slam2d/grid_refiner.hpp"
#include "strata/estimator/slam2d/laser_scan.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"
#include "strata/estimator/slam2d/pose_graph.hpp"
#include "strata/estimator/slam2d/submap_store.hpp"

#include <cstdint>
#include <vector>

namespace strata::estimator::slam2d {

struct PoseSigma {
  double translation_m = 0.05;
  double rotation_rad = 0.01;
};

struct Slam2dConfig {
  Pose2d T_base_laser;
  float min_range_m = 0.0F;
  float max_range_m = 30.0F;
  float insertion_voxel_m = 0.025F;
  std::size_t match_min_points = 200;  // adaptive voxel filter for local matching
  float match_max_voxel_m = 0.5F;
  std::size_t loop_min_points = 200;   // and for loop-closure search
  float loop_max_voxel_m = 0.9F;
  SubmapStoreConfig submaps;
  // Local matching: an optional correlative search around the prediction, then Gauss-Newton.
  CorrelativeMatcherConfig local_search;
  GridRefinerConfig local_matching;
  // Motion filter: a scan becomes a node when it moved this far, turned this much or this long passed.
  double node_min_distance_m = 0.2;
  double node_min_angle_rad = 0.0175;
  double node_max_interval_s = 5.0;
  // Graph constraints.
  PoseSigma submap_sigma{0.05, 0.01};       // node in the submaps it was inserted into
  PoseSigma consecutive_sigma{0.02, 0.004}; // consecutive nodes, from the local matches
  PoseSigma odometry_sigma{0.1, 0.05};      // consecutive nodes, from odometry
  PoseSigma loop_sigma{0.05, 0.01};         // loop closures (robust)
  // Loop closure.
  BranchAndBoundConfig loop_search{7.0, 0.52, 1024, 1024};
  GridRefinerConfig loop_refinement{1.0, 0.0, 0.0, 20};  // no pull towards the (drifted) estimate
  float loop_min_score = 0.55F;
  double loop_max_distance_m = 15.0;
  int loop_every_n_nodes = 3;
  int loop_min_node_gap = 100;  // submaps this few nodes back are already tied to the node by the local chain
  // Loop closures are robust beyond 3 sigma (whitened): a wrong match pulls with a bounded force.
  PoseGraphConfig graph{20, 3.0};
  // Optimise the graph inside add_scan every n nodes; 0 leaves it to the caller's optimise() (onboard:
  // a background task, because the sparse solver allocates and takes milliseconds).
  int optimize_every_n_nodes = 90;
  int max_scans = 20000;
  int max_nodes = 10000;
  int max_points_per_scan = 1440;
  int max_constraints = 80000;
};

struct Slam2dCounters {
  std::uint64_t scans = 0;
  std::uint64_t nodes = 0;
  std::uint64_t scans_dropped = 0;      // no capacity for the scan
  std::uint64_t scans_without_points = 0;
  std::uint64_t odometry_rejected = 0;  // non-finite odometry poses
  std::uint64_t no_return = 0;          // readings
  std::uint64_t out_of_range = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t loop_searches = 0;
  std::uint64_t loop_closures = 0;      // accepted constraints
  std::uint64_t loop_candidates_scored = 0;
  std::uint64_t optimisations = 0;
  std::uint64_t constraints_dropped = 0;
  std::uint64_t submaps_not_started = 0;
  std::uint64_t node_points_dropped = 0;  // the node point arenas (map rendering, loop search) were full
};

struct Slam2dScanResult {
  bool accepted = false;
  bool became_node = false;
  Pose2d T_local_base;               // the matched pose in the local frame
  Eigen::Matrix3d match_covariance = Eigen::Matrix3d::Identity();  // of the local match, (x, y, yaw)
  double match_probability = 0.0;   // mean probability of the matched points
};

class LidarSlam2d {
 public:
  core::InitStatus init(const Slam2dConfig& config);

  // One scan with the odometry pose at its time (T_odom_base), or nullptr without odometry (the scan
  // matcher then starts from the last pose).
  Slam2dScanResult add_scan(const LaserScanView& scan, const Pose2d* T_odom_base);

  // Optimises the pose graph with the constraints so far.
  PoseGraphSolveReport optimise();
  // The last optimisation, after the last scan.
  void finish();

  int scan_count() const { return static_cast<int>(scans_.size()); }
  double scan_time_s(int i) const { return scans_[static_cast<std::size_t>(i)].time_s; }
  // The optimised pose of scan i, T_world_base.
  Pose2d scan_pose(int i) const;
  int node_count() const { return static_cast<int>(nodes_.size()); }
  Pose2d node_pose(int node) const { return graph_.pose(nodes_[static_cast<std::size_t>(node)].graph_index); }
  // The node's insertion points in the base frame.
  std::span<const Eigen::Vector2f> node_points(int node) const;
  const SubmapStore& submaps() const { return submaps_; }
  const PoseGraph2d& graph() const { return graph_; }
  const Slam2dCounters& counters() const { return counters_; }
  const Slam2dConfig& config() const { return config_; }

 private:
  struct Node {
    double time_s = 0.0;
    Pose2d T_local_base;
    Pose2d T_odom_base;
    bool has_odometry = false;
    int graph_index = -1;
    std::size_t points_begin = 0;
    std::size_t points_end = 0;
    std::size_t loop_points_begin = 0;
    std::size_t loop_points_end = 0;
  };
  struct Scan {
    double time_s = 0.0;
    int anchor_node = -1;
    Pose2d T_node_base;
  };

  void add_node(double time_s, const Pose2d& T_local_base, const Pose2d* T_odom_base);
  bool add_constraint(int from, int to, const Pose2d& T_from_to, const PoseSigma& sigma, bool robust);
  void search_loop_closures(int node);
  void search_loop_closure(int node, int submap, std::span<const Eigen::Vector2f> points, const Pose2d& T_world_node,
                           const Pose2d& T_world_submap);
  Pose2d T_world_local() const;

  Slam2dConfig config_;
  SubmapStore submaps_;
  PoseGraph2d graph_;
  BranchAndBoundMatcher loop_matcher_;
  std::vector<Node> nodes_;
  std::vector<Scan> scans_;
  std::vector<Eigen::Vector2f> node_points_;   // arena: insertion points of every node, base frame
  std::vector<Eigen::Vector2f> loop_points_;   // arena: loop-search points of every node, base frame
  // Per-scan scratch.
  std::vector<Eigen::Vector2f> points_base_;
  std::vector<Eigen::Vector2f> match_points_;
  std::vector<Eigen::Vector2f> filter_scratch_;
  std::vector<Eigen::Vector2f> points_local_;

  bool have_pose_ = false;
  Pose2d T_local_last_;        // the last scan's matched pose
  Pose2d T_odom_last_;
  bool have_odom_last_ = false;
  int last_node_ = -1;
  int nodes_since_optimise_ = 0;
  Slam2dCounters counters_;
};

}  // namespace strata::estimator::slam2d
