#pragma once
// An occupancy probability grid over caller-owned storage, axis-aligned in the local map frame.
// Each cell holds a 15-bit code: 0 = never observed, 1..32767 = a probability in [0.1, 0.9]. The top bit
// marks cells already updated by the scan being inserted, so a cell crossed by several rays of one scan
// (near the sensor) counts once, and a hit beats a miss in the same scan.
#include "strata/estimator/slam2d/pose2d.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace strata::estimator::slam2d {

inline constexpr float kMinProbability = 0.1F;
inline constexpr float kMaxProbability = 0.9F;
inline constexpr std::uint16_t kUnknownCell = 0;
inline constexpr std::uint16_t kUpdateMarker = 1U << 15;

std::uint16_t probability_to_cell(float probability);
float cell_to_probability(std::uint16_t cell);  // 0 for an unknown cell

// cell -> the cell after multiplying its odds by odds(p), with the update marker set. An unknown cell
// starts from p itself. Built once at start-up, shared by every grid.
class OddsUpdateTable {
 public:
  explicit OddsUpdateTable(float update_probability);
  std::uint16_t apply(std::uint16_t cell) const { return table_[cell]; }

 private:
  std::vector<std::uint16_t> table_;
};

// Cell (ix, iy) covers [min_x + ix * res, min_x + (ix + 1) * res) x [min_y + iy * res, ...).
struct GridLimits {
  double resolution_m = 0.05;
  double min_x_m = 0.0;
  double min_y_m = 0.0;
  int width = 0;
  int height = 0;
  std::size_t cell_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

// The bounding box of observed cells, inclusive; empty when max < min.
struct CellBox {
  int min_x = 0, min_y = 0, max_x = -1, max_y = -1;
  bool empty() const { return max_x < min_x || max_y < min_y; }
};

class ProbabilityGrid {
 public:
  // Uses `storage` (at least limits.cell_count() cells) and clears it to unknown.
  void attach(std::span<std::uint16_t> storage, const GridLimits& limits);

  const GridLimits& limits() const { return limits_; }
  const CellBox& known_box() const { return known_; }

  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < limits_.width && iy < limits_.height; }
  std::uint16_t cell(int ix, int iy) const { return cells_[index(ix, iy)]; }
  float probability(int ix, int iy) const { return contains(ix, iy) ? cell_to_probability(cell(ix, iy)) : 0.0F; }

  // The cell holding a point of the local frame (it may lie outside the grid).
  Eigen::Vector2i cell_of(const Eigen::Vector2d& point_m) const;
  Eigen::Vector2d cell_centre(int ix, int iy) const;

  // Inserts one scan: `hits_m` (in the local frame) get a hit, the cells between `origin_m` and each hit a
  // miss. `touched` is scratch of fixed capacity for the update markers; cells that do not fit in it, or
  // hits outside the grid, are skipped and counted in the return value.
  std::size_t insert(std::span<const Eigen::Vector2f> hits_m, const Eigen::Vector2d& origin_m,
                     const OddsUpdateTable& hit, const OddsUpdateTable& miss, std::vector<std::uint32_t>& touched);

  // Copies the observed part into `storage` and makes `out` a grid over it. Returns false when the
  // storage is too small.
  bool crop_into(std::span<std::uint16_t> storage, ProbabilityGrid& out) const;

 private:
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(limits_.width) + static_cast<std::size_t>(ix);
  }
  void update(std::size_t i, const OddsUpdateTable& table, std::vector<std::uint32_t>& touched, std::size_t& skipped);
  void grow_known(int ix, int iy);

  GridLimits limits_;
  std::uint16_t* cells_ = nullptr;
  CellBox known_;
};

}  // namespace strata::estimator::slam2d
