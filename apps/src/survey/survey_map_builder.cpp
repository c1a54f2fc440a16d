#include "survey_map_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "stage_clock.hpp"
#include "strata/apps/survey_pipeline.hpp"

namespace strata::apps {

namespace {

namespace sv = estimator::survey;
using Clock = StageClock;

mapper::PinholeCamera pinhole_of(const sv::SurveyCamera& c) {
  mapper::PinholeCamera p;
  p.width_px = c.width_px;
  p.height_px = c.height_px;
  p.fx = p.fy = c.f_px;
  p.cx = c.cx_px;
  p.cy = c.cy_px;
  p.k1 = c.k1;
  p.k2 = c.k2;
  return p;
}

}  // namespace

bool survey_map_settings(const sv::IncrementalReconstruction& reconstruction, const SurveyOptions& options, SurveyMapSettings& out) {
  const std::vector<Eigen::Vector3d> points = reconstruction.points();
  const std::vector<sv::PlacedFrame> placed = reconstruction.placed_frames();
  if (points.empty() || placed.empty()) return false;
  std::vector<double> z;
  for (const Eigen::Vector3d& p : points) z.push_back(p.z());
  std::sort(z.begin(), z.end());
  out.ground_z_m = z[z.size() / 2];
  out.relief_m = z[z.size() * 98 / 100] - z[z.size() * 2 / 100];
  std::vector<double> heights;
  for (const sv::PlacedFrame& p : placed) heights.push_back(p.T_world_camera.translation().z() - out.ground_z_m);
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
  const double height_m = std::max(1.0, heights[heights.size() / 2]);
  const sv::SurveyCamera camera = reconstruction.camera();
  out.gsd_m = options.gsd_m > 0.0 ? options.gsd_m : std::max(0.01, std::round(100.0 * height_m / camera.f_px) / 100.0);
  out.footprint_radius_m = 1.3 * height_m * 0.5 * std::hypot(camera.width_px, camera.height_px) / camera.f_px;
  return true;
}

SurveyMapBuilder::SurveyMapBuilder(const SurveyMapSettings& settings, const sv::DensificationConfig& dense,
                                   const mapper::SurfaceInterpolationConfig& surface, const mapper::GridGeometry& grid)
    : settings_(settings), densifier_(dense), surface_(surface, grid) {}

core::InitResult<std::unique_ptr<SurveyMapBuilder>> SurveyMapBuilder::create(const SurveyOptions& options,
                                                                             const SurveyMapSettings& settings,
                                                                             const mapper::GeodeticAnchor& anchor,
                                                                             const std::filesystem::path& map_dir) {
  const mapper::GridGeometry grid{settings.gsd_m};
  sv::DensificationConfig dense;
  if (!options.grid_points) dense.max_grid_points = 0;
  mapper::SurfaceInterpolationConfig surface;
  // Farmland gives dense points in patches (bare soil and crop rows defeat the matcher): the surface
  // bridges up to surface_bridge_m between them, where fields are flat, rather than leaving holes.
  surface.search_radius_m = options.surface_bridge_m;
  surface.max_distance_m = options.surface_bridge_m;
  std::unique_ptr<SurveyMapBuilder> builder(new SurveyMapBuilder(settings, dense, surface, grid));

  std::error_code ec;
  std::filesystem::remove_all(map_dir, ec);
  STRATA_TRY(store, mapper::TileStore::open(map_dir, grid, anchor));
  builder->store_ = std::move(store);
  mapper::TileMapConfig map_config;
  map_config.grid = grid;
  map_config.pool.byte_budget = options.map_budget_mib << 20;
  map_config.ortho.max_footprint_m = 2.0 * settings.footprint_radius_m;
  // The footprint search and the occlusion march span the terrain's relief as the tie points show it,
  // with margin, rather than the mapper's mountain-proof default.
  map_config.ortho.terrain_relief_m = std::max(10.0, 3.0 * settings.relief_m);
  // Where no DSM cell is known yet, frames drape onto the median ground height, so the orthomosaic
  // covers every placed frame's footprint (docs/survey.md says where that is flat-ground accurate).
  map_config.ortho.ground_height_m = settings.ground_z_m;
  STRATA_TRY(map, mapper::TileMap::create(map_config, *builder->store_));
  builder->map_ = std::move(map);
  return builder;
}

void SurveyMapBuilder::make_resident(double x_m, double y_m) {
  map_->prefetch_around(x_m, y_m, settings_.footprint_radius_m);
  mapper::TilePool& pool = map_->pool();
  pool.poll();
  while (!pool.idle()) {
    pool.service_io(16);
    pool.poll();
  }
}

void SurveyMapBuilder::map_frame(const sv::PlacedFrame& frame, const std::vector<sv::PlacedFrame>& placed,
                                 const sv::IncrementalReconstruction& reconstruction, SurveyImageCache& images,
                                 core::Timestamp stamp) {
  std::string error;
  const sv::SurveyImage* image = images.get(frame.input_index, error);
  if (image == nullptr) return;  // it was read for the pose stage: only a file changed since fails here
  const Clock::time_point t_dense = Clock::now();
  const sv::SurveyImage reference_image = *image;  // the cache may evict it while the neighbours load
  const sv::SurveyCamera camera = reconstruction.camera();
  const sv::PosedView reference{&reference_image.grey, &reference_image.rgb, camera, frame.T_world_camera};
  // Neighbours: the nearest placed frames whose footprints can overlap this one.
  std::vector<std::pair<double, std::size_t>> by_distance;
  for (std::size_t j = 0; j < placed.size(); ++j) {
    if (placed[j].input_index == frame.input_index) continue;
    const double d = (placed[j].T_world_camera.translation() - frame.T_world_camera.translation()).head<2>().norm();
    if (d < settings_.footprint_radius_m) by_distance.emplace_back(d, j);
  }
  std::sort(by_distance.begin(), by_distance.end());
  const auto max_neighbours = static_cast<std::size_t>(densifier_.config().max_neighbours);
  if (by_distance.size() > max_neighbours) by_distance.resize(max_neighbours);
  std::vector<sv::SurveyImage> neighbour_images;
  neighbour_images.reserve(by_distance.size());
  std::vector<sv::PosedView> neighbours;
  for (const auto& [d, j] : by_distance) {
    const sv::SurveyImage* n = images.get(placed[j].input_index, error);
    if (n == nullptr) continue;
    neighbour_images.push_back(*n);
    neighbours.push_back({&neighbour_images.back().grey, &neighbour_images.back().rgb, camera, placed[j].T_world_camera});
  }
  const Eigen::Vector3d c = frame.T_world_camera.translation();
  make_resident(c.x(), c.y());
  if (densifier_.densify(reference, neighbours, reconstruction.tie_points(frame.input_index)).ok()) {
    const sv::DensificationResult& dense = densifier_.result();
    xs_.clear();
    ys_.clear();
    zs_.clear();
    vs_.clear();
    // A point far off the frame's median height (beyond three times the survey's relief, at least
    // 20 m) is a false match that two neighbours happened to confirm: one would pull a patch of the
    // DSM as wide as the surface bridges.
    zs_.reserve(dense.points.size());
    for (const sv::DensePoint& p : dense.points) zs_.push_back(p.p_world.z());
    double median_z = 0.0;
    if (!zs_.empty()) {
      std::nth_element(zs_.begin(), zs_.begin() + static_cast<std::ptrdiff_t>(zs_.size() / 2), zs_.end());
      median_z = zs_[zs_.size() / 2];
    }
    zs_.clear();
    const double max_offset_m = std::max(20.0, 3.0 * settings_.relief_m);
    for (const sv::DensePoint& p : dense.points) {
      if (std::abs(p.p_world.z() - median_z) > max_offset_m) {
        ++counts_.height_outliers;
        continue;
      }
      xs_.push_back(p.p_world.x());
      ys_.push_back(p.p_world.y());
      zs_.push_back(p.p_world.z());
      vs_.push_back(p.variance_m2);
      cloud_.push_back(p);
      ++counts_.dense_points;
    }
    counts_.grid_points += dense.counts.grid_points_kept;
    counts_.tie_points += dense.counts.tie_points_kept;
    surface_.interpolate({xs_, ys_, zs_, vs_});
    surface_.feed(*map_, stamp);
    counts_.dsm_cells += surface_.counts().cells_fed;
  }
  counts_.dense_s += seconds_since(t_dense);

  const Clock::time_point t_ortho = Clock::now();
  const mapper::ColorImageView view{reference_image.rgb.width, reference_image.rgb.height, reference_image.rgb.width * 3,
                                    reference_image.rgb.pixels};
  map_->integrate_ortho(view, pinhole_of(camera), frame.T_world_camera, stamp);
  counts_.ortho_s += seconds_since(t_ortho);
  ++counts_.frames;
}

core::InitStatus SurveyMapBuilder::flush() { return map_->pool().flush_all_blocking(); }

}  // namespace strata::apps
