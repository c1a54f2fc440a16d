#pragma once
// One frame's DSM from its dense points (OpenREALM §3.4): a regular grid at the map's resolution over
// the points' footprint, each cell's height by inverse-distance weighting of its k nearest points
// within a search radius, and each cell then fed to the tile map as one height sample with a variance
// from the IDW spread (docs/survey.md).
//  - Weights are true 1/d^p (p = `power`; 2 by default, Shepard's choice: a point twice as far counts a
//    quarter, so the surface follows its nearest samples and the spread stays local; 1 smooths more).
//  - A point within `centre_tolerance_m` of a cell's centre takes the cell (1/d has no value at 0).
//  - A cell whose nearest point is farther than `max_distance_m` stays empty: no extrapolation past
//    the footprint's edge or across holes.
//  - Variance of a cell: the weighted spread of the neighbours' heights about the estimate plus their
//    weighted mean variance, floored at min_variance_m2.
// Points are plain spans (the mapper does not depend on the estimator). Storage for points, buckets and
// the grid is reserved by the constructor up to the caps; a frame beyond them is cut and counted.
// A uniform bucket grid (cells of search_radius_m) answers the neighbour queries: no allocation per
// cell or per frame.
#include <cstdint>
#include <span>
#include <vector>

#include "strata/core/time.hpp"
#include "strata/mapper/grid_geometry.hpp"

namespace strata::mapper {

class TileMap;

struct SurfaceInterpolationConfig {
  double power = 2.0;
  int k_nearest = 8;                 // at most kMaxSurfaceNeighbours
  double search_radius_m = 3.0;
  double max_distance_m = 1.5;       // to the nearest point, for a cell to get a height
  double centre_tolerance_m = 1e-3;
  double min_variance_m2 = 1e-4;
  int max_points = 1 << 18;
  int max_cells = 1 << 20;           // grid cells per frame (a 100 x 100 m footprint at 0.1 m)
  int max_buckets = 1 << 16;         // the bucket edge grows beyond search_radius_m to stay within this
};

inline constexpr int kMaxSurfaceNeighbours = 32;

// One frame's points in the map frame; the four spans have one length.
struct SurfacePointsView {
  std::span<const double> x_m;
  std::span<const double> y_m;
  std::span<const double> z_m;
  std::span<const double> variance_m2;
};

struct SurfaceCounts {
  std::uint64_t points_used = 0;
  std::uint64_t points_invalid = 0;    // non-finite coordinate, or variance not finite and positive
  std::uint64_t points_over_cap = 0;   // beyond max_points, or the spans' lengths differ
  std::uint64_t cells_interpolated = 0;
  std::uint64_t cells_exact = 0;       // taken by a point at the centre
  std::uint64_t cells_empty = 0;       // nearest point beyond max_distance_m (or none in the radius)
  std::uint64_t cells_over_cap = 0;    // beyond max_cells: not computed
  std::uint64_t cells_fed = 0;         // handed to the tile map
};

struct SurfaceEstimate {
  double z_m = 0.0;
  double variance_m2 = 0.0;
  int neighbours = 0;
  bool exact = false;
};

class SurfaceInterpolator {
 public:
  SurfaceInterpolator(const SurfaceInterpolationConfig& config, const GridGeometry& grid);

  const SurfaceInterpolationConfig& config() const { return config_; }
  const SurfaceCounts& counts() const { return counts_; }

  // Replaces the last frame: indexes the points and computes every cell of their bounding box.
  void interpolate(const SurfacePointsView& points);
  // The IDW estimate at any point from the indexed points; false where the cell would be empty.
  bool estimate(double x_m, double y_m, SurfaceEstimate& out) const;
  // Every computed (non-empty) cell of the last frame as one height sample at its centre.
  void feed(TileMap& map, core::Timestamp stamp);

  // The last frame's grid: cells [first_cell.i, + columns) x [first_cell.j, + rows), row-major from
  // the south; NaN where empty.
  CellIndex first_cell() const { return first_cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  float height_m(int column, int row) const { return height_m_[static_cast<std::size_t>(row * columns_ + column)]; }
  float variance_m2(int column, int row) const { return variance_m2_[static_cast<std::size_t>(row * columns_ + column)]; }

 private:
  void index_points(const SurfacePointsView& points);

  SurfaceInterpolationConfig config_;
  GridGeometry grid_;
  SurfaceCounts counts_;
  // The indexed points (valid only), sorted by bucket.
  std::vector<double> px_, py_, pz_, pvar_;
  std::vector<int> bucket_start_;
  std::vector<int> bucket_of_;  // per input point, -1 when skipped
  double bucket_x0_m_ = 0.0, bucket_y0_m_ = 0.0, bucket_edge_m_ = 1.0;
  int bucket_cols_ = 0, bucket_rows_ = 0;
  double min_x_m_ = 0.0, min_y_m_ = 0.0, max_x_m_ = 0.0, max_y_m_ = 0.0;
  // The grid.
  CellIndex first_cell_;
  int columns_ = 0, rows_ = 0;
  std::vector<float> height_m_, variance_m2_;
};

}  // namespace strata::mapper
