// TileMap::integrate_ortho: gimbal frames draped onto the DSM (see OrthoConfig in tile_map.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "strata/mapper/tile_map.hpp"

namespace strata::mapper {

namespace {

// DSM heights of resident tiles (the ground plane where a resident tile has none), with the last
// tile cached (marching along a ray stays in one tile).
class HeightReader {
 public:
  HeightReader(const TilePool& pool, double ground_height_m) : pool_(pool), ground_m_(static_cast<float>(ground_height_m)) {}
  float at(CellIndex c) {
    const TileKey key = tile_of(c);
    if (!(key == key_)) {
      key_ = key;
      tile_ = pool_.find(key);
    }
    if (tile_ == nullptr) return std::numeric_limits<float>::quiet_NaN();
    const auto k = static_cast<std::size_t>(offset_in_tile(c));
    return tile_->elevation.count[k] > 0 ? tile_->elevation.height_m[k] : ground_m_;
  }

 private:
  const TilePool& pool_;
  float ground_m_;
  TileKey key_{INT32_MIN, INT32_MIN};
  const Tile* tile_ = nullptr;
};

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
  double luminance() const { return 0.299 * r + 0.587 * g + 0.114 * b; }
};

// Bilinear sample at (u, v), pixel centres at integers; false outside the image.
bool sample_bilinear(const ColorImageView& image, double u, double v, Rgb& out) {
  if (!(u >= 0.0 && v >= 0.0 && u <= image.width - 1.0 && v <= image.height - 1.0)) return false;
  const int u0 = std::min(static_cast<int>(u), image.width - 2), v0 = std::min(static_cast<int>(v), image.height - 2);
  const double fu = u - u0, fv = v - v0;
  const std::uint8_t* p00 = image.rgb.data() + static_cast<std::size_t>(v0) * static_cast<std::size_t>(image.stride_bytes) + 3 * static_cast<std::size_t>(u0);
  const std::uint8_t* p10 = p00 + image.stride_bytes;
  double c[3];
  for (int ch = 0; ch < 3; ++ch) {
    const double top = p00[ch] + fu * (p00[3 + ch] - p00[ch]);
    const double bottom = p10[ch] + fu * (p10[3 + ch] - p10[ch]);
    c[ch] = top + fv * (bottom - top);
  }
  out = {c[0], c[1], c[2]};
  return true;
}

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); }

}  // namespace

void TileMap::integrate_ortho(const ColorImageView& image, const PinholeCamera& camera,
                              const Eigen::Isometry3d& T_map_camera, core::Timestamp stamp) {
  pool_->begin_update();
  cached_key_ = {INT32_MIN, INT32_MIN};
  stamp_cs_ = map_clock_centiseconds(stamp);
  ++counters_.ortho_frames;
  const OrthoConfig& cfg = config_.ortho;
  const GridGeometry& grid = config_.grid;
  const Eigen::Vector3d C = T_map_camera.translation();
  const Eigen::Matrix3d R = T_map_camera.rotation();
  const bool shape_ok = camera.valid() && image.width == camera.width_px && image.height == camera.height_px &&
                        image.width >= 2 && image.height >= 2 && image.stride_bytes >= 3 * image.width &&
                        image.rgb.size() >= static_cast<std::size_t>(image.stride_bytes) * static_cast<std::size_t>(image.height - 1) +
                                                3 * static_cast<std::size_t>(image.width);
  if (!shape_ok || !C.allFinite() || !R.allFinite() || !grid.in_range(C.x(), C.y())) {
    ++counters_.samples_outside_map;
    return;
  }
  HeightReader dsm(*pool_, cfg.ground_height_m);
  double nadir_height = static_cast<double>(dsm.at(grid.cell_of(C.x(), C.y())));
  if (std::isnan(nadir_height)) nadir_height = cfg.ground_height_m;  // the tile below is not in memory yet
  if (std::isnan(nadir_height)) {
    ++counters_.ortho_frames_without_dsm;
    return;
  }

  // Footprint: the image corners' rays (undistorted: distortion moves them by a few pixels) met with
  // the planes nadir height -/+ relief, clamped to max_footprint_m around the nadir point.
  double x_lo = C.x(), x_hi = C.x(), y_lo = C.y(), y_hi = C.y();
  const std::array<std::array<double, 2>, 4> corners{{{0.0, 0.0}, {camera.width_px - 1.0, 0.0}, {0.0, camera.height_px - 1.0},
                                                      {camera.width_px - 1.0, camera.height_px - 1.0}}};
  for (const auto& corner : corners) {
    const Eigen::Vector3d d = R * Eigen::Vector3d((corner[0] - camera.cx) / camera.fx, (corner[1] - camera.cy) / camera.fy, 1.0);
    for (const double plane_z : {nadir_height - cfg.terrain_relief_m, nadir_height + cfg.terrain_relief_m}) {
      double reach = cfg.max_footprint_m;
      if (d.z() < -1e-9) reach = std::min(reach, std::max(0.0, (plane_z - C.z()) / d.z()) * d.head<2>().norm());
      const Eigen::Vector2d dir = d.head<2>().norm() > 1e-12 ? Eigen::Vector2d(d.head<2>().normalized()) : Eigen::Vector2d::Zero();
      x_lo = std::min(x_lo, C.x() + reach * dir.x());
      x_hi = std::max(x_hi, C.x() + reach * dir.x());
      y_lo = std::min(y_lo, C.y() + reach * dir.y());
      y_hi = std::max(y_hi, C.y() + reach * dir.y());
    }
  }
  const CellIndex c_lo = grid.cell_of(x_lo, y_lo), c_hi = grid.cell_of(x_hi, y_hi);
  const Eigen::Matrix3d R_camera_map = R.transpose();
  // Undistorted normalised radius beyond which the distortion polynomial can fold back into the image.
  const double r2_max = 2.25 * std::max(std::pow(camera.cx / camera.fx, 2) + std::pow(camera.cy / camera.fy, 2),
                                        std::pow((camera.width_px - camera.cx) / camera.fx, 2) +
                                            std::pow((camera.height_px - camera.cy) / camera.fy, 2));

  // One visible cell: its view quality and the colour sampled for it.
  auto view_of = [&](CellIndex c, double h, double& quality, Rgb& colour) {
    const Eigen::Vector3d P(grid.cell_centre_x_m(c), grid.cell_centre_y_m(c), h);
    const Eigen::Vector3d p_camera = R_camera_map * (P - C);
    if (!(p_camera.z() > 0.0)) return false;
    const double xn = p_camera.x() / p_camera.z(), yn = p_camera.y() / p_camera.z();
    if (xn * xn + yn * yn > r2_max) return false;
    double u = 0.0, v = 0.0;
    if (!camera.project(p_camera, u, v) || !sample_bilinear(image, u, v, colour)) return false;
    const Eigen::Vector3d to_camera = C - P;
    const double nadir_cos = to_camera.z() / to_camera.norm();
    const double border_px = std::min({u, v, image.width - 1.0 - u, image.height - 1.0 - v});
    quality = nadir_cos * std::min(1.0, (border_px + 1.0) / cfg.feather_px);
    return quality >= cfg.min_quality;
  };

  // Pass 1: the highest surface in the footprint (where occlusion marching can stop) and, where the
  // mosaic already has colour, the exposure gain that matches this frame to it.
  double h_max = nadir_height;
  double old_luminance = 0.0, new_luminance = 0.0;
  std::int64_t overlaps = 0;
  for (std::int64_t j = c_lo.j; j <= c_hi.j; ++j) {
    for (std::int64_t i = c_lo.i; i <= c_hi.i; ++i) {
      const double h = static_cast<double>(dsm.at({i, j}));
      if (std::isnan(h)) continue;
      h_max = std::max(h_max, h);
      if (!cfg.balance_exposure || ((i ^ j) & 3) != 0) continue;  // a quarter of the cells is plenty
      const Tile* tile = pool_->find(tile_of({i, j}));
      const auto k = static_cast<std::size_t>(offset_in_tile({i, j}));
      if (tile == nullptr || tile->ortho.nadir_quality[k] == 0) continue;
      double q = 0.0;
      Rgb colour;
      if (!view_of({i, j}, h, q, colour)) continue;
      const Rgb old{static_cast<double>(tile->ortho.rgb[3 * k]), static_cast<double>(tile->ortho.rgb[3 * k + 1]),
                    static_cast<double>(tile->ortho.rgb[3 * k + 2])};
      old_luminance += old.luminance();
      new_luminance += colour.luminance();
      ++overlaps;
    }
  }
  double gain = 1.0;
  if (overlaps >= 50 && new_luminance > 0.0) gain = std::clamp(old_luminance / new_luminance, cfg.min_gain, cfg.max_gain);
  counters_.last_exposure_gain = gain;

  // Pass 2: occlusion test and blending.
  const double step_m = grid.resolution_m;
  for (std::int64_t j = c_lo.j; j <= c_hi.j; ++j) {
    for (std::int64_t i = c_lo.i; i <= c_hi.i; ++i) {
      const CellIndex c{i, j};
      const double h = static_cast<double>(dsm.at(c));
      if (std::isnan(h)) continue;
      double quality = 0.0;
      Rgb colour;
      if (!view_of(c, h, quality, colour)) continue;
      // March from the cell towards the camera until the ray is above every surface in the footprint.
      const double px = grid.cell_centre_x_m(c), py = grid.cell_centre_y_m(c);
      const double dx = C.x() - px, dy = C.y() - py;
      const double horizontal_m = std::sqrt(dx * dx + dy * dy);
      const double rise_per_m = horizontal_m > 1e-9 ? (C.z() - h) / horizontal_m : std::numeric_limits<double>::infinity();
      bool occluded = false;
      for (double s = step_m; s < horizontal_m; s += step_m) {
        const double ray_z = h + rise_per_m * s;
        if (ray_z > h_max) break;
        const double hs = static_cast<double>(dsm.at(grid.cell_of(px + dx * (s / horizontal_m), py + dy * (s / horizontal_m))));
        if (!std::isnan(hs) && hs > ray_z + cfg.occlusion_tolerance_m) {
          occluded = true;
          break;
        }
      }
      if (occluded) {
        ++counters_.ortho_cells_occluded;
        continue;
      }
      Tile* tile = tile_for(c);
      if (tile == nullptr) continue;
      const auto k = static_cast<std::size_t>(offset_in_tile(c));
      OrthoLayer& ortho = tile->ortho;
      const double old_quality = ortho.nadir_quality[k] / 255.0;
      double w = 1.0;
      if (ortho.nadir_quality[k] != 0) w = std::clamp(0.5 + (quality - old_quality) / (2.0 * cfg.feather_quality), 0.0, 1.0);
      if (ortho.observations[k] < kCountMax) ++ortho.observations[k];
      stamp_cell(c);
      if (w <= 0.0) continue;
      const double mixed[3] = {colour.r * gain, colour.g * gain, colour.b * gain};
      for (std::size_t ch = 0; ch < 3; ++ch) {
        const double old = ortho.rgb[3 * k + ch];
        ortho.rgb[3 * k + ch] = to_byte(old + w * (mixed[ch] - old));
      }
      ortho.nadir_quality[k] = to_byte(255.0 * std::max(quality, old_quality));
      ++counters_.ortho_cells_written;
      ++counters_.cell_updates;
    }
  }
}

}  // namespace strata::mapper
