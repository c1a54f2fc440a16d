#pragma once
// The multi-resolution maximum grids of branch-and-bound scan matching (Hess et al. 2016, §V.C): level h
// holds, for each cell x, the largest probability in the 2^h x 2^h window starting at x. A candidate's
// score at level h is therefore an upper bound on the score of every finer candidate inside it.
// Probabilities are stored as 0..255 over [kMinProbability, kMaxProbability]; unknown cells are 0.
#include "strata/estimator/slam2d/probability_grid.hpp"

#include <cstdint>
#include <vector>

namespace strata::estimator::slam2d {

class PrecomputationStack {
 public:
  // Room for a grid of up to `max_cells` (width x height) and `depth` levels; allocates once.
  void reserve(std::size_t max_cells, int max_width, int max_height, int depth);

  // Builds all levels for `grid`; false when the grid is larger than the reserved size.
  bool build(const ProbabilityGrid& grid);

  int depth() const { return depth_; }
  const GridLimits& limits() const { return limits_; }
  // Level h at grid cell (ix, iy); 0 outside the level.
  std::uint8_t value(int h, int ix, int iy) const {
    const Level& l = levels_[static_cast<std::size_t>(h)];
    const int x = ix + l.pad;
    const int y = iy + l.pad;
    if (x < 0 || y < 0 || x >= l.width || y >= l.height) return 0;
    return data_[l.offset + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) + static_cast<std::size_t>(x)];
  }

 private:
  struct Level {
    std::size_t offset = 0;
    int pad = 0;  // level cell 0 is grid cell -pad
    int width = 0;
    int height = 0;
  };
  std::vector<std::uint8_t> data_;
  std::vector<std::uint8_t> scratch_;
  std::vector<Level> levels_;
  GridLimits limits_;
  int depth_ = 0;
  std::size_t max_cells_ = 0;
  int max_width_ = 0;
  int max_height_ = 0;
};

}  // namespace strata::estimator::slam2d
