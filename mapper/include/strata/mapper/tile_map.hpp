#pragma once
// The mapper's front door: lidar rays and depth frames with their poses in, tile layers updated.
// Every input is one update of the tile pool (tiles it touches stay in memory until the next), and
// every sample that could not be used is counted by reason, never dropped silently: outside the map
// (non-finite or absurd coordinates), tile not in memory yet (requested; the update is deferred),
// out of the sensor's valid range. Runs on the mapper task: no allocation, no blocking.
#include <cstdint>
#include <limits>
#include <memory>
#include <span>

#include <Eigen/Geometry>

#include "strata/core/time.hpp"
#include "strata/mapper/camera_model.hpp"
#include "strata/mapper/elevation_fusion.hpp"
#include "strata/mapper/grid_geometry.hpp"
#include "strata/mapper/occupancy_update.hpp"
#include "strata/mapper/tile_pool.hpp"

namespace strata::mapper {

struct DepthIntegrationConfig {
  double min_range_m = 0.3;   // D435i: closer is invalid
  double max_range_m = 10.0;  // beyond, the error is too large to map with
  // Depth noise sigma = k * z^2 (D435i: subpixel 0.08 / (f 430 px * baseline 0.05 m) = 0.0037 / m)
  double sigma_per_m2 = 0.0037;
  double min_sigma_m = 0.005;
  // The occupancy layer is the map at flight height: points with z in [slice_min, slice_max] (map
  // frame) are obstacles there, and free space is cleared along the rays to them, for every
  // free_space_stride-th pixel in each direction: 8 gives 6 360 rays a frame at 848 x 480, 190 k rays/s
  // at 30 fps (24 RPLIDARs' worth); a ray per pixel would cost 64x that and add little.
  double slice_min_z_m = 0.5;
  double slice_max_z_m = 3.0;
  int free_space_stride = 8;
  // A DSM is the top surface, seen from above: points higher than the camera by more than this are
  // surfaces seen from below or the side (a ceiling, a mine's roof, a canopy) and give no height (they
  // still count for occupancy). Infinite: every point is a height sample.
  double max_height_above_camera_m = std::numeric_limits<double>::infinity();
};

// Orthorectification of gimbal frames onto the DSM (OpenREALM's most-nadir rule, with feathering):
// every DSM cell in the frame's footprint is projected into the image, tested for occlusion against
// the DSM, and coloured by bilinear sampling. A view's quality is cos(angle from nadir) times a
// falloff within feather_px of the image border; a view better than the cell's by more than
// feather_quality replaces it, a worse one by more is ignored, and in between the two blend in
// proportion, so seams between frames fade over a band instead of cutting.
struct OrthoConfig {
  double min_quality = 0.3;          // cos 72 deg: views more oblique than that never write
  double feather_quality = 0.1;      // the blending band, in quality units
  double feather_px = 32.0;          // border falloff
  double terrain_relief_m = 60.0;    // the footprint is searched between the nadir height -/+ this
  double max_footprint_m = 600.0;    // and never farther from the nadir point than this
  double occlusion_tolerance_m = 0.3;
  bool balance_exposure = true;      // scale the frame to match the mosaic where they overlap
  double min_gain = 0.5, max_gain = 2.0;
  // Cells of resident tiles without a DSM height are draped at this height (NaN: only where the DSM
  // has one): a flat-ground survey before, or without, a surface model.
  double ground_height_m = std::numeric_limits<double>::quiet_NaN();
};

// An RGB8 image, row-major, stride in bytes.
struct ColorImageView {
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
  std::span<const std::uint8_t> rgb;
};

struct TileMapConfig {
  GridGeometry grid;
  TilePoolConfig pool;
  ElevationFusionConfig elevation;
  OccupancyConfig occupancy;
  DepthIntegrationConfig depth;
  OrthoConfig ortho;
};

// A depth image as the driver delivers it: 16-bit depth units, pinhole intrinsics (depth frames are
// rectified, so no distortion), row-major with a stride in pixels.
struct DepthImageView {
  int width = 0;
  int height = 0;
  int stride_px = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double depth_unit_m = 0.001;
  std::span<const std::uint16_t> depth;  // 0: no depth
};

// One lidar revolution already in the map frame (the perception front-end de-skews it and projects
// it through the vehicle's attitude): all rays start at origin; `hit` false means the beam reached
// end without a return (free space up to there, no obstacle).
struct PlanarRaysView {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  std::span<const float> end_x_m;
  std::span<const float> end_y_m;
  std::span<const std::uint8_t> hit;
};

struct TileMapCounters {
  std::uint64_t rays_integrated = 0;
  std::uint64_t depth_frames = 0;
  std::uint64_t depth_points_used = 0;       // valid pixels (consecutive ones in one cell fuse as one)
  std::uint64_t depth_points_invalid = 0;   // 0 or out of [min, max] range
  std::uint64_t depth_points_overhead = 0;  // above max_height_above_camera_m: occupancy only
  std::uint64_t samples_outside_map = 0;    // non-finite pose or point
  std::uint64_t cell_updates = 0;
  std::uint64_t cell_updates_deferred = 0;  // tile not in memory yet
  std::uint64_t elevation_rejected_below = 0;
  std::uint64_t elevation_raised = 0;
  std::uint64_t ortho_frames = 0;
  std::uint64_t ortho_frames_without_dsm = 0;  // no DSM (nor ground plane) under the camera yet: nothing to drape onto
  std::uint64_t ortho_cells_written = 0;
  std::uint64_t ortho_cells_occluded = 0;
  double last_exposure_gain = 1.0;
};

class TileMap {
 public:
  // The pool is the map's memory; the store is where tiles go when they leave it.
  static core::InitResult<std::unique_ptr<TileMap>> create(const TileMapConfig& config, TileStore& store);

  const GridGeometry& grid() const { return config_.grid; }
  TilePool& pool() { return *pool_; }
  const TilePool& pool() const { return *pool_; }
  const TileMapCounters& counters() const { return counters_; }

  // The working set follows the vehicle: requests the tiles within radius_m of (x_m, y_m) so they are
  // in memory before data lands on them (its own pool update: older tiles may make room).
  void prefetch_around(double x_m, double y_m, double radius_m);

  void integrate_rays(const PlanarRaysView& rays, core::Timestamp stamp);
  void integrate_depth(const DepthImageView& image, const Eigen::Isometry3d& T_map_camera, core::Timestamp stamp);
  // A gimbal frame draped onto the DSM already in the map (orthophoto layer).
  void integrate_ortho(const ColorImageView& image, const PinholeCamera& camera, const Eigen::Isometry3d& T_map_camera,
                       core::Timestamp stamp);
  // One height sample (a DSM point from photogrammetry, a GNSS-surveyed point): map frame, variance.
  void integrate_height(double x_m, double y_m, double z_m, double variance_m2, core::Timestamp stamp);

  // What the map holds at a point: nullopt-like NaN height / 0 log-odds when unknown or not resident.
  struct CellValue {
    float height_m = 0.0f;
    float variance_m2 = 0.0f;
    std::uint16_t height_count = 0;
    std::int16_t log_odds_milli = 0;
    bool resident = false;
  };
  CellValue at(double x_m, double y_m) const;

 private:
  TileMap(const TileMapConfig& config, std::unique_ptr<TilePool> pool);
  // The tile of a cell, cached for runs of cells in the same tile.
  Tile* tile_for(CellIndex c);
  void update_height(CellIndex c, float z_m, float variance_m2);
  void add_occupancy(CellIndex c, std::int16_t step);
  void stamp_cell(CellIndex c);
  void trace_free(double x0, double y0, double x1, double y1);  // misses up to, not including, the end cell

  TileMapConfig config_;
  OccupancySteps occupancy_steps_;
  std::unique_ptr<TilePool> pool_;
  TileMapCounters counters_;
  std::uint32_t stamp_cs_ = 0;
  TileKey cached_key_{INT32_MIN, INT32_MIN};
  Tile* cached_tile_ = nullptr;
};

}  // namespace strata::mapper
