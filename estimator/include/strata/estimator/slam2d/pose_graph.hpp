#pragma once
// The pose graph of planar SLAM: poses (scan nodes and submap origins) joined by relative-pose
// constraints (scan matches within a trajectory, loop closures), optimized by Levenberg–Marquardt on the
// sparse normal equations. Each constraint costs 0.5 * rho(|S e|^2) with e from relative_pose_error(),
// S its square-root information and rho the identity, or Huber's loss for `robust` constraints (loop
// closures, where a wrong match must not pull the map apart), applied as an IRLS weight.
//
// The normal equations are kept in 3x3 blocks, ordered once per sparsity pattern by AMD on the block
// graph, and stored as the upper triangle already in that order, so Eigen's SimplicialLDLT factorizes
// them without a permuted copy. Values are summed straight into slots computed with the pattern.
//
// Allocation:
//   - init(): every array sized by max_poses and max_constraints (poses, constraints, weights, the
//     pose-to-variable map). add_pose(), add_constraint(), set_pose() and set_fixed() never allocate.
//   - optimize() after the pattern changed (a pose or constraint was added, or a pose fixed or freed,
//     since the last optimize()): Eigen allocates the block pattern, the AMD ordering, the sparse
//     matrix's index arrays, the solver's symbolic analysis (the pattern of L) and the solution vectors.
//   - every factorization (one per LM iteration): Eigen's SimplicialLDLT::factorize allocates the outer
//     index of an unused temporary (4 * (3 * free poses + 1) bytes). Nothing else allocates.
//   Stack: Eigen keeps its work arrays on the stack below EIGEN_STACK_ALLOCATION_LIMIT (8 MiB here):
//   48 bytes per free pose in the factorization and 32 in the AMD ordering (not at once), ~480 KiB for
//   10,000 poses, so optimize() belongs on a thread with a stack of a few MiB.
// Not thread-safe: the caller serializes add_*() and optimize() (e.g. the background task owns it).
#include "strata/core/status.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cstdint>
#include <vector>

namespace strata::estimator::slam2d {

struct PoseGraphConstraint2d {
  int from = 0;  // pose indices
  int to = 0;
  Pose2d T_from_to;  // measured pose of `to` in the frame of `from`
  // Residual r = sqrt_information * e, e = (dx_m, dy_m, dyaw_rad) (see relative_pose_error.hpp); any S
  // with S^T S = information works, the upper Cholesky factor is the usual one.
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
  bool robust = false;  // Huber loss (loop closures), else plain least squares
};

struct PoseGraphConfig {
  int max_iterations = 20;  // LM iterations (factorizations) per optimize()
  // Whitened residual norm |S e| beyond which a robust constraint's cost grows linearly.
  double huber_scale = 1.0;
  // Damping: (H + lambda * D) step = -g with D = diag(H), each entry at least min_diagonal so that a
  // direction no constraint observes stays positive definite.
  double initial_lambda = 1e-4;
  double max_lambda = 1e32;  // beyond this the step is hopeless: stop, not converged
  double min_diagonal = 1e-6;
  // A step is taken when the actual cost decrease is at least this fraction of the predicted one.
  double min_relative_decrease = 1e-3;
  // Converged when an accepted step lowers the cost by at most function_tolerance * cost, when the
  // step is at most parameter_tolerance * (|x| + parameter_tolerance), or when the largest gradient
  // entry is at most gradient_tolerance.
  double function_tolerance = 1e-6;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
};

struct PoseGraphSolveReport {
  int iterations = 0;  // factorizations tried
  int accepted_steps = 0;
  int rejected_steps = 0;
  int factorization_failures = 0;
  double initial_cost = 0.0;  // 0.5 * sum of rho(|r|^2)
  double final_cost = 0.0;
  bool converged = false;
  bool pattern_rebuilt = false;      // the graph changed since the last optimize()
  int downweighted_constraints = 0;  // robust constraints beyond huber_scale at the final poses
  std::int64_t factor_nonzeros = 0;  // entries of the Cholesky factor L: the ordering's fill-in
};

struct PoseGraphCounters {
  std::uint64_t poses_rejected_full = 0;
  std::uint64_t poses_rejected_non_finite = 0;
  std::uint64_t constraints_rejected_full = 0;
  std::uint64_t constraints_rejected_bad_index = 0;  // out of range, or from == to
  std::uint64_t constraints_rejected_non_finite = 0;
  std::uint64_t bad_pose_calls = 0;  // set_pose / set_fixed with a bad index or a non-finite pose
};

class PoseGraph2d {
 public:
  // Sizes every array; may be called again to start an empty graph.
  core::InitStatus init(int max_poses, int max_constraints, const PoseGraphConfig& config);

  int add_pose(const Pose2d& initial);  // its index, or -1 when full or not finite (counted)
  bool add_constraint(const PoseGraphConstraint2d& constraint);  // false when full or invalid (counted)
  // Pose 0 is fixed when added (the gauge); fixed poses are not moved by optimize().
  bool set_fixed(int pose, bool fixed);  // false for a bad index (counted)
  bool set_pose(int pose, const Pose2d& T_world_pose);  // false for a bad index or non-finite (counted)

  const Pose2d& pose(int index) const { return poses_[static_cast<std::size_t>(index)]; }  // 0 <= index < pose_count()
  bool fixed(int index) const { return fixed_[static_cast<std::size_t>(index)] != 0; }
  // The IRLS weight of a constraint at the poses of the last optimize(): 1, or below 1 for a robust
  // constraint whose whitened residual exceeds huber_scale (a likely wrong loop closure).
  double constraint_weight(int index) const { return weight_[static_cast<std::size_t>(index)]; }
  int pose_count() const { return pose_count_; }
  int constraint_count() const { return constraint_count_; }
  const PoseGraphCounters& counters() const { return counters_; }

  PoseGraphSolveReport optimize();

 private:
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  void rebuild_pattern();
  // Cost at `poses`; the robust weights of each constraint go to `weights`.
  double evaluate(const std::vector<Pose2d>& poses, std::vector<double>& weights) const;
  // Cost, normal matrix values (undamped diagonal kept in diagonal_) and -gradient at poses_.
  double linearize();
  void set_damping(double lambda);
  double huber_weight(double squared_norm) const;
  double loss(double squared_norm, bool robust) const;

  PoseGraphConfig config_;
  int max_poses_ = 0;
  int max_constraints_ = 0;
  int pose_count_ = 0;
  int constraint_count_ = 0;
  std::vector<Pose2d> poses_;
  std::vector<Pose2d> trial_poses_;
  std::vector<std::uint8_t> fixed_;
  std::vector<PoseGraphConstraint2d> constraints_;
  std::vector<double> weight_;
  std::vector<double> trial_weight_;
  PoseGraphCounters counters_;

  // Pattern state, valid while pattern_dirty_ is false.
  bool pattern_dirty_ = true;
  int variable_count_ = 0;            // free poses
  std::vector<int> variable_of_pose_;  // block index in elimination order, -1 when fixed
  std::vector<int> block_rank_;        // per constraint: position of its off-diagonal block in its column
  std::vector<int> scratch_order_;     // pose-order variable -> elimination order, while rebuilding
  std::vector<Eigen::Triplet<double, int>> links_;  // block pattern entries, while rebuilding
  SparseMatrix normal_;                // upper triangle of H (+ damping on the diagonal)
  Eigen::VectorXd diagonal_;           // undamped diagonal of H
  Eigen::VectorXd negative_gradient_;
  Eigen::VectorXd step_;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>> solver_;
};

}  // namespace strata::estimator::slam2d
