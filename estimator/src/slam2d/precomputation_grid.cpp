#include "strata/estimator/slam2d/precomputation_grid.hpp"

#include <algorithm>
#include <cmath>

namespace strata::estimator::slam2d {

namespace {

std::uint8_t cell_score(std::uint16_t cell) {
  if (cell == kUnknownCell) return 0;
  const float p = cell_to_probability(cell);
  return static_cast<std::uint8_t>(std::lround(255.0F * (p - kMinProbability) / (kMaxProbability - kMinProbability)));
}

// out[k] = max(in[k - shift], in[k]) for k < n_out, reading 0 outside in[0, n_in): the maximum of two
// windows `shift` apart is the maximum over their union. Plain loops, so the compiler vectorises them.
void max_of_shifted(const std::uint8_t* in, int n_in, int shift, std::uint8_t* out, int n_out) {
  const int both_end = std::min(n_in, n_out);
  for (int k = 0; k < std::min(shift, n_out); ++k) out[k] = k < n_in ? in[k] : std::uint8_t{0};
  for (int k = shift; k < both_end; ++k) out[k] = std::max(in[k - shift], in[k]);
  for (int k = std::max(shift, both_end); k < n_out; ++k) out[k] = k - shift < n_in ? in[k - shift] : std::uint8_t{0};
}

}  // namespace

void PrecomputationStack::reserve(std::size_t max_cells, int max_width, int max_height, int depth) {
  depth_ = depth;
  max_cells_ = max_cells;
  max_width_ = max_width;
  max_height_ = max_height;
  // Bound each level by the largest grid of max_cells cells with sides of at most max_width/max_height.
  auto level_bound = [&](int h) {
    const std::size_t pad = (std::size_t{1} << h) - 1;
    return max_cells + pad * static_cast<std::size_t>(max_width + max_height) + pad * pad;
  };
  std::size_t total = 0;
  for (int h = 0; h < depth; ++h) total += level_bound(h);
  data_.assign(total, 0);
  scratch_.assign(level_bound(depth - 1), 0);
  levels_.assign(static_cast<std::size_t>(depth), Level{});
}

bool PrecomputationStack::build(const ProbabilityGrid& grid) {
  const GridLimits& g = grid.limits();
  if (g.cell_count() > max_cells_ || g.width > max_width_ || g.height > max_height_ || g.cell_count() == 0) return false;
  limits_ = g;
  // Level 0 is the grid itself, as scores.
  std::size_t offset = 0;
  for (int h = 0; h < depth_; ++h) {
    Level& l = levels_[static_cast<std::size_t>(h)];
    const int w = 1 << h;
    l.pad = w - 1;
    l.width = g.width + w - 1;
    l.height = g.height + w - 1;
    l.offset = offset;
    offset += static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height);
  }
  std::uint8_t* base = data_.data();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      base[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x)] =
          cell_score(grid.cell(x, y));
    }
  }
  // Level h from level h - 1 (shift s = 2^(h-1)): first along rows, then along columns. Level h's index
  // k is level h-1's index k - s at the same grid cell, because the pads differ by s.
  for (int h = 1; h < depth_; ++h) {
    const Level& prev = levels_[static_cast<std::size_t>(h - 1)];
    const Level& l = levels_[static_cast<std::size_t>(h)];
    const int shift = 1 << (h - 1);
    const std::uint8_t* in = data_.data() + prev.offset;
    for (int y = 0; y < prev.height; ++y) {
      max_of_shifted(in + static_cast<std::size_t>(y) * static_cast<std::size_t>(prev.width), prev.width, shift,
                     scratch_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width), l.width);
    }
    std::uint8_t* out = data_.data() + l.offset;
    const std::size_t row = static_cast<std::size_t>(l.width);
    for (int y = 0; y < l.height; ++y) {
      std::uint8_t* dst = out + static_cast<std::size_t>(y) * row;
      const bool upper = y - shift >= 0 && y - shift < prev.height;
      const bool lower = y < prev.height;
      const std::uint8_t* a = upper ? scratch_.data() + static_cast<std::size_t>(y - shift) * row : nullptr;
      const std::uint8_t* b = lower ? scratch_.data() + static_cast<std::size_t>(y) * row : nullptr;
      if (a && b) {
        for (std::size_t k = 0; k < row; ++k) dst[k] = std::max(a[k], b[k]);
      } else if (a || b) {
        std::copy_n(a ? a : b, row, dst);
      } else {
        std::fill_n(dst, row, std::uint8_t{0});
      }
    }
  }
  return true;
}

}  // namespace strata::estimator::slam2d
