#pragma once
// Accuracy of a map directory against the simulated world it was flown in (issue 7): the DSM's
// vertical error against the world's true top surface, cell by cell and at the surveyed check points,
// and the orthophoto's horizontal error at the check targets, each found in the ortho layer by a
// matched filter with the ideal target pattern. Tiles are read from the store one at a time (or the
// few under one target), so a large map needs little memory. Offline: allocates freely.
//
// Frames: the truth is in the sim world frame (local ENU at the simulated GNSS's origin); the map is in
// its own frame (local ENU at its map.txt anchor, the navigation origin). When the map's anchor is the
// world origin, or the map has none, the two are taken as one; otherwise truth points are carried
// world -> WGS84 -> map frame (MapWorldFrames).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "strata/core/status.hpp"
#include "strata/mapper/geodetic_anchor.hpp"
#include "strata/mapper/tile_store.hpp"
#include "strata/sim/world/field_world.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::apps {

// The simulated GNSS's default origin (sim::GnssEmulatorConfig), which the shipped sim configs'
// navigation.origin repeats: the world frame's place on the Earth.
inline constexpr mapper::GeodeticAnchor kSimWorldOrigin{47.3977, 8.5456, 488.0};

// World frame <-> map frame: the identity, or exact conversions through WGS84 between two local ENU
// frames.
class MapWorldFrames {
 public:
  // Identity when map_anchor is empty or equal to world_origin (to 1e-9 deg and 1 mm).
  static core::InitResult<MapWorldFrames> create(const std::optional<mapper::GeodeticAnchor>& map_anchor,
                                                 const mapper::GeodeticAnchor& world_origin);
  MapWorldFrames(MapWorldFrames&&) noexcept;
  MapWorldFrames& operator=(MapWorldFrames&&) noexcept;
  ~MapWorldFrames();

  bool identity() const { return impl_ == nullptr; }
  Eigen::Vector3d world_to_map(const Eigen::Vector3d& p_world_m) const;
  Eigen::Vector3d map_to_world(const Eigen::Vector3d& p_map_m) const;

 private:
  struct Impl;
  explicit MapWorldFrames(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct MapEvaluationOptions {
  double search_radius_m = 5.0;   // targets are looked for within this of their true position
  double min_coverage = 0.5;      // share of the true target square's cells with ortho colour
  double min_score = 0.6;         // normalised cross-correlation at the peak
  // Mean white minus mean black quadrant, grey in [0, 1]. The simulated gimbal camera's targets come
  // out at 0.1 to 0.2 (white about 0.75, black barely below the grass at 0.5), a flat patch near 0.
  double min_contrast = 0.04;
  double max_second_peak = 0.8;   // the best other peak (beyond ambiguity_radius_m) over the best
  double ambiguity_radius_m = 0.6;
  bool open_sky = true;  // truth surface by a ray from high above (field); false: from below the ceiling
};

struct ErrorStats {
  std::size_t count = 0;
  double mean_m = 0.0;  // signed: map minus truth (bias)
  double rmse_m = 0.0;
  double p95_abs_m = 0.0;
  double max_abs_m = 0.0;
};

struct DsmEvaluation {
  std::size_t tiles = 0;
  std::size_t tiles_damaged = 0;
  std::size_t cells_with_height = 0;
  std::size_t cells_without_truth = 0;  // no world surface under them (outside the world's area)
  ErrorStats error;                     // over cells with a height and a truth
  // The same at the cells holding the nodes of a 5 m grid in the map frame (OpenREALM's vertical
  // accuracy is given on such a grid): one sample per 25 m^2, whatever the map's resolution.
  ErrorStats error_5m_grid;
};

struct CheckPointResult {
  int id = 0;
  Eigen::Vector3d truth_m = Eigen::Vector3d::Zero();  // map frame
  // DSM: height of the cell at the truth minus the truth's.
  std::optional<double> dsm_dz_m;
  // Orthophoto.
  bool in_coverage = false;  // enough of the true target square has ortho colour
  bool found = false;
  std::string reason;        // why not found
  double found_x_m = 0.0, found_y_m = 0.0;  // map frame
  double dx_m = 0.0, dy_m = 0.0;            // found minus truth
  double score = 0.0;                       // NCC at the peak (also for rejected detections)
  double contrast = 0.0;
  double second_peak = 0.0;  // the best NCC away from the peak
};

struct MapEvaluation {
  double resolution_m = 0.0;
  bool frames_identity = true;
  DsmEvaluation dsm;
  std::vector<CheckPointResult> points;
  ErrorStats check_dz;  // DSM at the check points with a height
  std::size_t ortho_in_coverage = 0;
  std::size_t ortho_found = 0;
  double ortho_rmse_x_m = 0.0, ortho_rmse_y_m = 0.0, ortho_rmse_m = 0.0;  // horizontal, over found points
  double ortho_mean_dx_m = 0.0, ortho_mean_dy_m = 0.0;
  std::vector<std::string> warnings;  // damaged tiles (skipped), as the store describes them
};

// Evaluates every tile of `store` against `world`; check_points empty for worlds without (mine, room).
// Fails (naming the store's directory) when the tile listing cannot be read.
core::InitResult<MapEvaluation> evaluate_map(mapper::TileStore& store, const sim::world::World& world,
                                             std::span<const sim::world::CheckPoint> check_points,
                                             const MapWorldFrames& frames, const MapEvaluationOptions& options = {});

// RMS, mean, 95th percentile and maximum of |e| (sorts `errors`).
ErrorStats error_stats(std::vector<double>& errors);

}  // namespace strata::apps
