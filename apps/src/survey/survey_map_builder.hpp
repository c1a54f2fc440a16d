#pragma once
// The survey's map stages for one placed frame at a time (OpenREALM's densification, surface and
// mosaicing stages): its dense points against its placed neighbours, their DSM by inverse-distance
// weighting into the tile map's elevation layer, then the frame draped onto that DSM into the
// orthophoto layer (most-nadir view wins, seams feathered). In flight a frame is mapped once the
// sliding window has left it, so its pose is settled; at the end the remaining ones follow.
#include <filesystem>
#include <memory>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/densification.hpp"
#include "strata/estimator/survey/incremental_reconstruction.hpp"
#include "strata/mapper/geodetic_anchor.hpp"
#include "strata/mapper/surface_interpolation.hpp"
#include "strata/mapper/tile_map.hpp"
#include "strata/mapper/tile_store.hpp"
#include "survey_image_cache.hpp"

namespace strata::apps {

struct SurveyOptions;

// What the map is laid out by, from the reconstruction so far.
struct SurveyMapSettings {
  double gsd_m = 0.1;
  double ground_z_m = 0.0;          // the median tie point height
  double relief_m = 0.0;            // their 2nd to 98th percentile span
  double footprint_radius_m = 0.0;  // half the image diagonal on the ground, with margin for tilt
};

// False (nothing set) while the reconstruction has no points.
bool survey_map_settings(const estimator::survey::IncrementalReconstruction& reconstruction, const SurveyOptions& options,
                         SurveyMapSettings& out);

struct SurveyMapCounts {
  std::size_t frames = 0;
  std::size_t dense_points = 0, grid_points = 0, tie_points = 0;
  std::size_t height_outliers = 0;  // dense points left out of the DSM and the cloud
  std::size_t dsm_cells = 0;
  double dense_s = 0.0, ortho_s = 0.0;
};

class SurveyMapBuilder {
 public:
  static core::InitResult<std::unique_ptr<SurveyMapBuilder>> create(const SurveyOptions& options, const SurveyMapSettings& settings,
                                                                    const mapper::GeodeticAnchor& anchor,
                                                                    const std::filesystem::path& map_dir);

  // `frame` is one of `placed`; its neighbours are the nearest other placed frames.
  void map_frame(const estimator::survey::PlacedFrame& frame, const std::vector<estimator::survey::PlacedFrame>& placed,
                 const estimator::survey::IncrementalReconstruction& reconstruction, SurveyImageCache& images,
                 core::Timestamp stamp);
  core::InitStatus flush();

  const SurveyMapSettings& settings() const { return settings_; }
  const SurveyMapCounts& counts() const { return counts_; }
  std::size_t ortho_cells() const { return map_->counters().ortho_cells_written; }
  const std::vector<estimator::survey::DensePoint>& cloud() const { return cloud_; }
  mapper::TileStore& store() { return *store_; }

 private:
  SurveyMapBuilder(const SurveyMapSettings& settings, const estimator::survey::DensificationConfig& dense,
                   const mapper::SurfaceInterpolationConfig& surface, const mapper::GridGeometry& grid);
  void make_resident(double x_m, double y_m);

  SurveyMapSettings settings_;
  std::unique_ptr<mapper::TileStore> store_;
  std::unique_ptr<mapper::TileMap> map_;
  estimator::survey::Densifier densifier_;
  mapper::SurfaceInterpolator surface_;
  std::vector<estimator::survey::DensePoint> cloud_;
  std::vector<double> xs_, ys_, zs_, vs_;
  SurveyMapCounts counts_;
};

}  // namespace strata::apps
