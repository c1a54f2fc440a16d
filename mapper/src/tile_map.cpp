#include "strata/mapper/tile_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/mapper/ray_traversal.hpp"

namespace strata::mapper {

TileMap::TileMap(const TileMapConfig& config, std::unique_ptr<TilePool> pool)
    : config_(config), occupancy_steps_(OccupancySteps::from(config.occupancy)), pool_(std::move(pool)) {}

core::InitResult<std::unique_ptr<TileMap>> TileMap::create(const TileMapConfig& config, TileStore& store) {
  const auto& d = config.depth;
  if (!(d.min_range_m > 0.0 && d.max_range_m > d.min_range_m) || d.free_space_stride < 1 ||
      !(d.slice_max_z_m > d.slice_min_z_m) || !(d.sigma_per_m2 >= 0.0) || !(d.min_sigma_m > 0.0)) {
    return core::InitError{core::ErrorCode::config_error,
                           "mapper depth: need 0 < min_range_m < max_range_m, slice_min_z_m < slice_max_z_m, "
                           "free_space_stride >= 1, sigma_per_m2 >= 0 and min_sigma_m > 0"};
  }
  const auto& o = config.occupancy;
  if (!(o.hit_log_odds > 0.0 && o.miss_log_odds < 0.0 && o.min_log_odds < 0.0 && o.max_log_odds > 0.0 &&
        o.max_log_odds < 30.0 && o.min_log_odds > -30.0)) {
    return core::InitError{core::ErrorCode::config_error,
                           "mapper occupancy: need hit > 0 > miss and min < 0 < max, |min|, |max| < 30 (log-odds)"};
  }
  if (!(config.elevation.gate_sigma > 0.0) || !(config.elevation.outlier_variance_m2 >= 0.0) ||
      !(config.elevation.min_variance_m2 > 0.0)) {
    return core::InitError{core::ErrorCode::config_error,
                           "mapper elevation: need gate_sigma > 0, outlier_variance_m2 >= 0, min_variance_m2 > 0"};
  }
  const auto& t = config.ortho;
  if (!(t.min_quality > 0.0 && t.min_quality < 1.0) || !(t.feather_quality > 0.0) || !(t.feather_px >= 1.0) ||
      !(t.terrain_relief_m >= 0.0) || !(t.max_footprint_m > 0.0) || !(t.occlusion_tolerance_m >= 0.0) ||
      !(t.min_gain > 0.0 && t.max_gain >= t.min_gain)) {
    return core::InitError{core::ErrorCode::config_error,
                           "mapper ortho: need 0 < min_quality < 1, feather_quality > 0, feather_px >= 1, "
                           "terrain_relief_m >= 0, max_footprint_m > 0, occlusion_tolerance_m >= 0, "
                           "0 < min_gain <= max_gain"};
  }
  STRATA_TRY(pool, TilePool::create(config.pool, store));
  return std::unique_ptr<TileMap>(new TileMap(config, std::move(pool)));
}

Tile* TileMap::tile_for(CellIndex c) {
  const TileKey key = tile_of(c);
  if (!(key == cached_key_)) {
    cached_key_ = key;
    cached_tile_ = pool_->tile_for_update(key);
  }
  if (cached_tile_ == nullptr) ++counters_.cell_updates_deferred;
  return cached_tile_;
}

void TileMap::stamp_cell(CellIndex c) {
  cached_tile_->updated_cs[static_cast<std::size_t>(offset_in_tile(c))] = stamp_cs_;
}

void TileMap::update_height(CellIndex c, float z_m, float variance_m2) {
  Tile* tile = tile_for(c);
  if (tile == nullptr) return;
  switch (fuse_height(tile->elevation, offset_in_tile(c), z_m, variance_m2, config_.elevation)) {
    case ElevationUpdate::rejected_below: ++counters_.elevation_rejected_below; return;
    case ElevationUpdate::raised: ++counters_.elevation_raised; break;
    default: break;
  }
  ++counters_.cell_updates;
  stamp_cell(c);
}

void TileMap::add_occupancy(CellIndex c, std::int16_t step) {
  Tile* tile = tile_for(c);
  if (tile == nullptr) return;
  add_log_odds(tile->occupancy, offset_in_tile(c), step, occupancy_steps_);
  ++counters_.cell_updates;
  stamp_cell(c);
}

void TileMap::prefetch_around(double x_m, double y_m, double radius_m) {
  pool_->begin_update();
  pool_->prefetch(config_.grid, x_m, y_m, radius_m);
}

void TileMap::trace_free(double x0, double y0, double x1, double y1) {
  trace_ray(config_.grid, x0, y0, x1, y1, [&](CellIndex c, bool is_end) {
    if (!is_end) add_occupancy(c, occupancy_steps_.miss);
  });
}

void TileMap::integrate_rays(const PlanarRaysView& rays, core::Timestamp stamp) {
  pool_->begin_update();
  cached_key_ = {INT32_MIN, INT32_MIN};
  stamp_cs_ = map_clock_centiseconds(stamp);
  const GridGeometry& grid = config_.grid;
  const std::size_t n = std::min({rays.end_x_m.size(), rays.end_y_m.size(), rays.hit.size()});
  if (!grid.in_range(rays.origin_x_m, rays.origin_y_m)) {
    counters_.samples_outside_map += n;
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double x1 = static_cast<double>(rays.end_x_m[k]), y1 = static_cast<double>(rays.end_y_m[k]);
    if (!grid.in_range(x1, y1)) {
      ++counters_.samples_outside_map;
      continue;
    }
    trace_free(rays.origin_x_m, rays.origin_y_m, x1, y1);
    add_occupancy(grid.cell_of(x1, y1), rays.hit[k] != 0 ? occupancy_steps_.hit : occupancy_steps_.miss);
    ++counters_.rays_integrated;
  }
}

void TileMap::integrate_height(double x_m, double y_m, double z_m, double variance_m2, core::Timestamp stamp) {
  pool_->begin_update();
  cached_key_ = {INT32_MIN, INT32_MIN};
  stamp_cs_ = map_clock_centiseconds(stamp);
  if (!config_.grid.in_range(x_m, y_m) || !std::isfinite(z_m) || !(variance_m2 > 0.0) || !std::isfinite(variance_m2)) {
    ++counters_.samples_outside_map;
    return;
  }
  update_height(config_.grid.cell_of(x_m, y_m), static_cast<float>(z_m), static_cast<float>(variance_m2));
}

namespace {

// Consecutive pixels of a row that land in the same cell (several per cell at 5 cm and a few metres)
// are one run: fused as their mean with the variance of a mean, and one occupancy hit. That is the
// same Kalman result as fusing them one by one (when they pass the gate) at a fraction of the cost,
// and one hit per cell per frame is the inverse sensor model's assumption anyway.
struct CellRun {
  CellIndex cell;
  bool active = false;
  bool in_slice = false;
  int count = 0;
  double sum_z_m = 0.0;
  double sum_variance_m2 = 0.0;
};

}  // namespace

void TileMap::integrate_depth(const DepthImageView& image, const Eigen::Isometry3d& T_map_camera, core::Timestamp stamp) {
  pool_->begin_update();
  cached_key_ = {INT32_MIN, INT32_MIN};
  stamp_cs_ = map_clock_centiseconds(stamp);
  ++counters_.depth_frames;
  const auto pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  const bool shape_ok = image.width > 0 && image.height > 0 && image.stride_px >= image.width &&
                        image.depth.size() >= static_cast<std::size_t>(image.stride_px) * static_cast<std::size_t>(image.height - 1) +
                                                  static_cast<std::size_t>(image.width) &&
                        image.fx > 0.0 && image.fy > 0.0;
  const Eigen::Matrix3d R = T_map_camera.rotation();
  const Eigen::Vector3d t = T_map_camera.translation();
  if (!shape_ok || !R.allFinite() || !t.allFinite() || !config_.grid.in_range(t.x(), t.y())) {
    counters_.samples_outside_map += pixels;
    return;
  }
  // Local copies: the tile writes below could alias members, which would keep the compiler from
  // holding these in registers across the pixel loop.
  const DepthIntegrationConfig cfg = config_.depth;
  const GridGeometry grid = config_.grid;
  const double inv_fx = 1.0 / image.fx, inv_fy = 1.0 / image.fy;
  const int stride = cfg.free_space_stride;
  std::uint64_t invalid = 0, used = 0, overhead = 0;
  const double overhead_z_m = t.z() + cfg.max_height_above_camera_m;
  CellRun run;
  auto flush = [&] {
    if (!run.active) return;
    if (run.count > 0) {
      update_height(run.cell, static_cast<float>(run.sum_z_m / run.count),
                    static_cast<float>(run.sum_variance_m2 / (static_cast<double>(run.count) * run.count)));
    }
    if (run.in_slice) add_occupancy(run.cell, occupancy_steps_.hit);
    run = CellRun{};
  };
  for (int v = 0; v < image.height; ++v) {
    const std::uint16_t* row = image.depth.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(image.stride_px);
    const double ray_y = (v - image.cy) * inv_fy;
    // A row's direction in the map frame changes linearly with u: p = z * (R * [ray_x, ray_y, 1]) + t.
    const Eigen::Vector3d row_base = R * Eigen::Vector3d(-image.cx * inv_fx, ray_y, 1.0);
    const Eigen::Vector3d du = R.col(0) * inv_fx;
    for (int u = 0; u < image.width; ++u) {
      const double z = row[u] * image.depth_unit_m;
      if (z < cfg.min_range_m || z > cfg.max_range_m) {
        ++invalid;
        continue;
      }
      // Finite and within max_range_m * |ray| of the camera, which passed in_range: no check needed.
      const Eigen::Vector3d p = z * (row_base + u * du) + t;
      ++used;

      const CellIndex c = grid.cell_of(p.x(), p.y());
      if (!(run.active && c == run.cell)) {
        flush();
        run.cell = c;
        run.active = true;
      }
      if (p.z() > overhead_z_m) {
        ++overhead;  // seen from below: no height, but an obstacle all the same
      } else {
        const double sigma = std::max(cfg.min_sigma_m, cfg.sigma_per_m2 * z * z);
        ++run.count;
        run.sum_z_m += p.z();
        run.sum_variance_m2 += sigma * sigma;
      }
      if (p.z() < cfg.slice_min_z_m || p.z() > cfg.slice_max_z_m) continue;
      run.in_slice = true;
      if (u % stride == 0 && v % stride == 0) trace_free(t.x(), t.y(), p.x(), p.y());
    }
    flush();
  }
  counters_.depth_points_invalid += invalid;
  counters_.depth_points_used += used;
  counters_.depth_points_overhead += overhead;
}

TileMap::CellValue TileMap::at(double x_m, double y_m) const {
  CellValue out;
  out.height_m = std::numeric_limits<float>::quiet_NaN();
  if (!config_.grid.in_range(x_m, y_m)) return out;
  const CellIndex c = config_.grid.cell_of(x_m, y_m);
  const Tile* tile = pool_->find(tile_of(c));
  if (tile == nullptr) return out;
  const auto k = static_cast<std::size_t>(offset_in_tile(c));
  out.resident = true;
  out.height_m = tile->elevation.height_m[k];
  out.variance_m2 = tile->elevation.variance_m2[k];
  out.height_count = tile->elevation.count[k];
  out.log_odds_milli = tile->occupancy.log_odds_milli[k];
  return out;
}

}  // namespace strata::mapper
