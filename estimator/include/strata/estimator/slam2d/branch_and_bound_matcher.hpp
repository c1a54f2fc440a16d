#pragma once
// Correlative scan matching by branch and bound (Hess et al. 2016, §V): every rotation of the scan in an
// angular window and every translation in a linear window, searched best-first over the precomputed
// maximum grids so that whole blocks of translations are discarded by one upper bound. The result is the
// exact best score on the grid's cell lattice, which the grid refiner then polishes.
#include "strata/core/status.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"
#include "strata/estimator/slam2d/precomputation_grid.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace strata::estimator::slam2d {

struct BranchAndBoundConfig {
  double linear_window_m = 7.0;     // half-width of the translation search
  double angular_window_rad = 0.52; // half-width of the rotation search (30 degrees)
  int max_angles = 1024;            // rotations tried at most; the angular step grows to fit
  int max_points = 1024;
};

struct BranchAndBoundMatch {
  bool found = false;
  float score = 0.0F;  // mean probability of the scan's cells (unknown cells count as kMinProbability)
  Pose2d T_grid_scan;
  std::uint64_t candidates_scored = 0;
};

class BranchAndBoundMatcher {
 public:
  core::InitStatus init(const BranchAndBoundConfig& config, int depth);

  // Searches around T_grid_initial for the pose whose points score best, accepting only a mean
  // probability above `min_score`. `points` are in the scan's frame.
  BranchAndBoundMatch match(const PrecomputationStack& stack, std::span<const Eigen::Vector2f> points,
                            const Pose2d& T_grid_initial, float min_score);

 private:
  struct Candidate {
    int angle = 0;
    int x = 0;  // cell offsets from the initial translation
    int y = 0;
    std::uint32_t score = 0;
  };
  std::uint32_t score(const PrecomputationStack& stack, int h, const Candidate& c) const;
  void search(const PrecomputationStack& stack, int h, Candidate* candidates, int count, Candidate& best,
              std::uint64_t& scored);

  BranchAndBoundConfig config_;
  int depth_ = 0;
  std::vector<Eigen::Vector2i> discrete_;  // rotated scans as grid cells, angle-major
  std::vector<Candidate> top_;
  std::vector<Candidate> children_;  // 4 per level
  int points_ = 0;
  int linear_cells_ = 0;
};

}  // namespace strata::estimator::slam2d
