#include "strata/mapper/surface_interpolation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "strata/mapper/tile_map.hpp"

namespace strata::mapper {

SurfaceInterpolator::SurfaceInterpolator(const SurfaceInterpolationConfig& config, const GridGeometry& grid)
    : config_(config), grid_(grid) {
  config_.k_nearest = std::clamp(config_.k_nearest, 1, kMaxSurfaceNeighbours);
  config_.max_points = std::max(config_.max_points, 0);
  config_.max_cells = std::max(config_.max_cells, 0);
  config_.max_buckets = std::max(config_.max_buckets, 1);
  if (!(config_.search_radius_m > 0.0)) config_.search_radius_m = grid_.resolution_m;
  const auto points = static_cast<std::size_t>(config_.max_points);
  px_.reserve(points);
  py_.reserve(points);
  pz_.reserve(points);
  pvar_.reserve(points);
  bucket_of_.reserve(points);
  bucket_start_.reserve(static_cast<std::size_t>(config_.max_buckets) + 1);
  height_m_.reserve(static_cast<std::size_t>(config_.max_cells));
  variance_m2_.reserve(static_cast<std::size_t>(config_.max_cells));
}

void SurfaceInterpolator::index_points(const SurfacePointsView& points) {
  const std::size_t given = std::max({points.x_m.size(), points.y_m.size(), points.z_m.size(), points.variance_m2.size()});
  const std::size_t complete = std::min({points.x_m.size(), points.y_m.size(), points.z_m.size(), points.variance_m2.size()});
  const std::size_t n = std::min(complete, static_cast<std::size_t>(config_.max_points));
  counts_.points_over_cap = given - n;

  // Validity and the bounding box.
  bucket_of_.assign(n, -1);
  min_x_m_ = min_y_m_ = std::numeric_limits<double>::infinity();
  max_x_m_ = max_y_m_ = -std::numeric_limits<double>::infinity();
  std::size_t valid = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = points.x_m[k], y = points.y_m[k], z = points.z_m[k], v = points.variance_m2[k];
    if (!grid_.in_range(x, y) || !std::isfinite(z) || !std::isfinite(v) || !(v > 0.0)) {
      ++counts_.points_invalid;
      continue;
    }
    bucket_of_[k] = 0;
    ++valid;
    min_x_m_ = std::min(min_x_m_, x);
    max_x_m_ = std::max(max_x_m_, x);
    min_y_m_ = std::min(min_y_m_, y);
    max_y_m_ = std::max(max_y_m_, y);
  }
  counts_.points_used = valid;
  px_.resize(valid);
  py_.resize(valid);
  pz_.resize(valid);
  pvar_.resize(valid);
  bucket_cols_ = bucket_rows_ = 0;
  if (valid == 0) return;

  // Buckets of the search radius, wider when the footprint would need too many.
  bucket_edge_m_ = config_.search_radius_m;
  const double width_m = max_x_m_ - min_x_m_, height_m = max_y_m_ - min_y_m_;
  while ((std::floor(width_m / bucket_edge_m_) + 1.0) * (std::floor(height_m / bucket_edge_m_) + 1.0) >
         static_cast<double>(config_.max_buckets))
    bucket_edge_m_ *= 2.0;
  bucket_x0_m_ = min_x_m_;
  bucket_y0_m_ = min_y_m_;
  bucket_cols_ = static_cast<int>(width_m / bucket_edge_m_) + 1;
  bucket_rows_ = static_cast<int>(height_m / bucket_edge_m_) + 1;
  const auto buckets = static_cast<std::size_t>(bucket_cols_) * static_cast<std::size_t>(bucket_rows_);

  // Counting sort by bucket.
  bucket_start_.assign(buckets + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (bucket_of_[k] < 0) continue;
    const int col = std::min(static_cast<int>((points.x_m[k] - bucket_x0_m_) / bucket_edge_m_), bucket_cols_ - 1);
    const int row = std::min(static_cast<int>((points.y_m[k] - bucket_y0_m_) / bucket_edge_m_), bucket_rows_ - 1);
    bucket_of_[k] = row * bucket_cols_ + col;
    ++bucket_start_[static_cast<std::size_t>(bucket_of_[k]) + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  // Back to front into each bucket's end, leaving bucket_start_[b + 1] at bucket b's first point.
  for (std::size_t k = n; k-- > 0;) {
    if (bucket_of_[k] < 0) continue;
    const auto slot = static_cast<std::size_t>(--bucket_start_[static_cast<std::size_t>(bucket_of_[k]) + 1]);
    px_[slot] = points.x_m[k];
    py_[slot] = points.y_m[k];
    pz_[slot] = points.z_m[k];
    pvar_[slot] = points.variance_m2[k];
  }
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b] = bucket_start_[b + 1];
  bucket_start_[buckets] = static_cast<int>(valid);
}

bool SurfaceInterpolator::estimate(double x_m, double y_m, SurfaceEstimate& out) const {
  if (bucket_cols_ == 0 || !std::isfinite(x_m) || !std::isfinite(y_m)) return false;
  const double radius = config_.search_radius_m;
  const double bx_lo = std::floor((x_m - radius - bucket_x0_m_) / bucket_edge_m_);
  const double bx_hi = std::floor((x_m + radius - bucket_x0_m_) / bucket_edge_m_);
  const double by_lo = std::floor((y_m - radius - bucket_y0_m_) / bucket_edge_m_);
  const double by_hi = std::floor((y_m + radius - bucket_y0_m_) / bucket_edge_m_);
  if (bx_hi < 0.0 || by_hi < 0.0 || bx_lo >= bucket_cols_ || by_lo >= bucket_rows_) return false;
  // Clamped before the conversion: a query far off the footprint must not overflow an int.
  const int col_lo = static_cast<int>(std::max(bx_lo, 0.0));
  const int col_hi = static_cast<int>(std::min(bx_hi, static_cast<double>(bucket_cols_ - 1)));
  const int row_lo = static_cast<int>(std::max(by_lo, 0.0));
  const int row_hi = static_cast<int>(std::min(by_hi, static_cast<double>(bucket_rows_ - 1)));

  // The k nearest within the radius, sorted by squared distance.
  std::array<std::pair<double, int>, kMaxSurfaceNeighbours> nearest{};
  const int k_max = config_.k_nearest;
  int found = 0;
  const double radius2 = radius * radius;
  for (int row = row_lo; row <= row_hi; ++row)
    for (int col = col_lo; col <= col_hi; ++col) {
      const auto b = static_cast<std::size_t>(row * bucket_cols_ + col);
      for (int p = bucket_start_[b]; p < bucket_start_[b + 1]; ++p) {
        const auto i = static_cast<std::size_t>(p);
        const double dx = px_[i] - x_m, dy = py_[i] - y_m;
        const double d2 = dx * dx + dy * dy;
        if (d2 > radius2 || (found == k_max && d2 >= nearest[static_cast<std::size_t>(k_max - 1)].first)) continue;
        int at = found < k_max ? found++ : k_max - 1;
        while (at > 0 && nearest[static_cast<std::size_t>(at - 1)].first > d2) {
          nearest[static_cast<std::size_t>(at)] = nearest[static_cast<std::size_t>(at - 1)];
          --at;
        }
        nearest[static_cast<std::size_t>(at)] = {d2, p};
      }
    }
  if (found == 0 || nearest[0].first > config_.max_distance_m * config_.max_distance_m) return false;

  out.neighbours = found;
  if (nearest[0].first <= config_.centre_tolerance_m * config_.centre_tolerance_m) {
    const auto i = static_cast<std::size_t>(nearest[0].second);
    out.z_m = pz_[i];
    out.variance_m2 = std::max(pvar_[i], config_.min_variance_m2);
    out.exact = true;
    return true;
  }
  out.exact = false;
  double sum_w = 0.0, sum_wz = 0.0, sum_wv = 0.0;
  std::array<double, kMaxSurfaceNeighbours> weights{};
  for (int n = 0; n < found; ++n) {
    const double d2 = nearest[static_cast<std::size_t>(n)].first;
    // 1/d^p; p = 2 and 1 without pow(), so the common cases are exact.
    const double w = config_.power == 2.0   ? 1.0 / d2
                     : config_.power == 1.0 ? 1.0 / std::sqrt(d2)
                                            : std::pow(d2, -0.5 * config_.power);
    const auto i = static_cast<std::size_t>(nearest[static_cast<std::size_t>(n)].second);
    weights[static_cast<std::size_t>(n)] = w;
    sum_w += w;
    sum_wz += w * pz_[i];
    sum_wv += w * pvar_[i];
  }
  const double z = sum_wz / sum_w;
  double spread = 0.0;
  for (int n = 0; n < found; ++n) {
    const double dz = pz_[static_cast<std::size_t>(nearest[static_cast<std::size_t>(n)].second)] - z;
    spread += weights[static_cast<std::size_t>(n)] * dz * dz;
  }
  out.z_m = z;
  out.variance_m2 = std::max((spread + sum_wv) / sum_w, config_.min_variance_m2);
  return true;
}

void SurfaceInterpolator::interpolate(const SurfacePointsView& points) {
  counts_ = {};
  index_points(points);
  columns_ = rows_ = 0;
  height_m_.clear();
  variance_m2_.clear();
  if (counts_.points_used == 0) return;

  first_cell_ = grid_.cell_of(min_x_m_, min_y_m_);
  const CellIndex last = grid_.cell_of(max_x_m_, max_y_m_);
  const double want_columns = static_cast<double>(last.i - first_cell_.i + 1);
  const double want_rows = static_cast<double>(last.j - first_cell_.j + 1);
  const double cap = static_cast<double>(config_.max_cells);
  columns_ = static_cast<int>(std::min(want_columns, cap));
  rows_ = columns_ > 0 ? static_cast<int>(std::min(want_rows, std::floor(cap / columns_))) : 0;
  const double cut = want_columns * want_rows - static_cast<double>(columns_) * rows_;
  counts_.cells_over_cap = static_cast<std::uint64_t>(std::min(cut, 1.8e19));

  const auto cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
  height_m_.assign(cells, std::numeric_limits<float>::quiet_NaN());
  variance_m2_.assign(cells, std::numeric_limits<float>::quiet_NaN());
  for (int row = 0; row < rows_; ++row)
    for (int column = 0; column < columns_; ++column) {
      const CellIndex c{first_cell_.i + column, first_cell_.j + row};
      SurfaceEstimate e;
      if (!estimate(grid_.cell_centre_x_m(c), grid_.cell_centre_y_m(c), e)) {
        ++counts_.cells_empty;
        continue;
      }
      ++counts_.cells_interpolated;
      if (e.exact) ++counts_.cells_exact;
      const auto at = static_cast<std::size_t>(row * columns_ + column);
      height_m_[at] = static_cast<float>(e.z_m);
      variance_m2_[at] = static_cast<float>(e.variance_m2);
    }
}

void SurfaceInterpolator::feed(TileMap& map, core::Timestamp stamp) {
  for (int row = 0; row < rows_; ++row)
    for (int column = 0; column < columns_; ++column) {
      const auto at = static_cast<std::size_t>(row * columns_ + column);
      if (std::isnan(height_m_[at])) continue;
      const CellIndex c{first_cell_.i + column, first_cell_.j + row};
      map.integrate_height(grid_.cell_centre_x_m(c), grid_.cell_centre_y_m(c), static_cast<double>(height_m_[at]),
                           static_cast<double>(variance_m2_[at]), stamp);
      ++counts_.cells_fed;
    }
}

}  // namespace strata::mapper
