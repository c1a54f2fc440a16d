#include "strata/apps/survey_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "strata/apps/map_exports.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/geo/local_geodetic_frame.hpp"
#include "strata/estimator/survey/densification.hpp"
#include "strata/estimator/survey/image_folder.hpp"
#include "strata/mapper/surface_interpolation.hpp"
#include "strata/mapper/tile_map.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::apps {

namespace {

namespace sv = estimator::survey;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Frames are read again by the dense and ortho stages: the last few stay decoded.
class ImageCache {
 public:
  ImageCache(const std::vector<sv::SurveyFrame>& frames, int width_px, std::size_t capacity)
      : frames_(frames), width_px_(width_px), capacity_(capacity) {}

  const sv::SurveyImage* get(std::size_t index, std::string& error) {
    const auto it = images_.find(index);
    if (it != images_.end()) {
      it->second.last_use = ++uses_;
      return &it->second.image;
    }
    auto loaded = sv::load_survey_image_at_width(frames_[index], width_px_);
    if (!loaded.ok()) {
      error = loaded.error().message;
      return nullptr;
    }
    if (images_.size() >= capacity_) {
      const auto oldest = std::min_element(images_.begin(), images_.end(),
                                           [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; });
      images_.erase(oldest);
    }
    Entry& e = images_[index];
    e.image = std::move(loaded.value());
    e.last_use = ++uses_;
    return &e.image;
  }

 private:
  struct Entry {
    sv::SurveyImage image;
    std::uint64_t last_use = 0;
  };
  const std::vector<sv::SurveyFrame>& frames_;
  int width_px_;
  std::size_t capacity_;
  std::map<std::size_t, Entry> images_;
  std::uint64_t uses_ = 0;
};

sv::SurveyCamera nominal_camera(const sv::SurveyImage& image) {
  sv::SurveyCamera c;
  c.width_px = image.grey.width;
  c.height_px = image.grey.height;
  c.f_px = image.camera.focal_px;
  c.cx_px = (c.width_px - 1) / 2.0;
  c.cy_px = (c.height_px - 1) / 2.0;
  return c;
}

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

// Brings the tiles within radius_m of (x, y) into memory before a frame's data lands on them.
void make_resident(mapper::TileMap& map, double x_m, double y_m, double radius_m) {
  map.prefetch_around(x_m, y_m, radius_m);
  mapper::TilePool& pool = map.pool();
  pool.poll();
  while (!pool.idle()) {
    pool.service_io(16);
    pool.poll();
  }
}

// The ground misalignment between frames at their shared points: every observing ray of a tie point
// is cut with the horizontal plane at the point's height, and the distance of that cut from the point
// is what a seam between the two frames would show there.
void measure_seams(const sv::IncrementalReconstruction& reconstruction, const std::vector<sv::PlacedFrame>& placed,
                   SurveyReport& report) {
  const sv::SurveyCamera camera = reconstruction.camera();
  double sum2 = 0.0;
  std::size_t n = 0;
  std::vector<double> distances_m;
  for (const sv::PlacedFrame& frame : placed) {
    for (const sv::TiePoint& tie : reconstruction.tie_points(frame.input_index)) {
      const Eigen::Vector2d xy = camera.undistort(tie.px_reference);
      const Eigen::Vector3d ray_world = frame.T_world_camera.linear() * xy.homogeneous();
      const Eigen::Vector3d c = frame.T_world_camera.translation();
      if (std::abs(ray_world.z()) < 1e-6) continue;
      const double s = (tie.p_world.z() - c.z()) / ray_world.z();
      if (!(s > 0.0)) continue;
      const double d2 = (c + s * ray_world - tie.p_world).head<2>().squaredNorm();
      sum2 += d2;
      distances_m.push_back(std::sqrt(d2));
      ++n;
    }
  }
  report.seam_samples = n;
  report.seam_rms_m = n == 0 ? 0.0 : std::sqrt(sum2 / static_cast<double>(n));
  if (n > 0) {
    std::sort(distances_m.begin(), distances_m.end());
    report.seam_median_m = distances_m[n / 2];
    report.seam_p95_m = distances_m[n * 95 / 100];
  }
}

core::InitStatus write_cloud_ply(const std::filesystem::path& path, const std::vector<sv::DensePoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": cannot create"};
  out << "ply\nformat binary_little_endian 1.0\ncomment strata survey dense cloud, map frame (ENU at the map's anchor), metres\n"
      << "element vertex " << points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "end_header\n";
  for (const sv::DensePoint& p : points) {
    const double xyz[3] = {p.p_world.x(), p.p_world.y(), p.p_world.z()};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    out.write(reinterpret_cast<const char*>(p.rgb.data()), 3);
  }
  if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": write failed"};
  return core::Ok{};
}

core::InitStatus write_trajectory(const std::filesystem::path& path, const std::vector<sv::SurveyFrame>& frames,
                                  const std::vector<sv::PlacedFrame>& placed) {
  estimator::eval::Trajectory trajectory;
  for (const sv::PlacedFrame& p : placed) {
    estimator::eval::StampedPose pose;
    pose.time = frames[p.input_index].capture_time;
    pose.p_world_body_m = p.T_world_camera.translation();
    pose.q_world_body = estimator::Quat(p.T_world_camera.linear());
    trajectory.push_back(pose);
  }
  std::sort(trajectory.begin(), trajectory.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return estimator::eval::write_tum(path.string(), trajectory);
}

}  // namespace

core::InitResult<SurveyReport> run_survey(const SurveyOptions& options, std::FILE* log) {
  const Clock::time_point t_start = Clock::now();
  SurveyReport report;
  STRATA_TRY(folder, sv::scan_image_folder(options.images_dir));
  report.images_found = folder.frames.size() + folder.skipped.size();
  for (const sv::SkippedFile& s : folder.skipped) {
    report.skipped.push_back(s.message);
    std::fprintf(log, "survey: skipped %s\n", s.message.c_str());
  }
  if (folder.frames.empty()) {
    return core::InitError{core::ErrorCode::not_found, options.images_dir.string() + ": no usable geotagged JPEG"};
  }
  const std::vector<sv::SurveyFrame>& frames = folder.frames;
  // The map frame: ENU at the first frame's fix (its height as tagged: the datum is kept as it is).
  const sv::GeoTag& origin_tag = frames.front().gps;
  STRATA_TRY(enu, estimator::geo::LocalGeodeticFrame::create({origin_tag.latitude_deg, origin_tag.longitude_deg, origin_tag.altitude_m}));

  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) return core::InitError{core::ErrorCode::io_error, options.out_dir.string() + ": cannot create: " + ec.message()};

  // --- pose stage: frames one at a time, paced when asked ---------------------------------------
  STRATA_TRY(reconstruction, sv::create_reconstruction(options.reconstruction));
  ImageCache cache(frames, options.work_width_px, 12);
  std::vector<bool> read_ok(frames.size(), false);
  const Clock::time_point t_flight = Clock::now();
  Clock::time_point t_last_frame = t_flight;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (options.realtime_fps > 0.0) {
      std::this_thread::sleep_until(t_flight + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(static_cast<double>(i) / options.realtime_fps)));
    }
    t_last_frame = Clock::now();
    std::string error;
    const Clock::time_point t_read = Clock::now();
    const sv::SurveyImage* image = cache.get(i, error);
    report.time.input_s += seconds_since(t_read);
    if (image == nullptr) {
      report.skipped.push_back(error);
      std::fprintf(log, "survey: skipped %s\n", error.c_str());
      continue;
    }
    read_ok[i] = true;
    ++report.frames_read;
    auto gnss = enu.wgs84_to_enu({frames[i].gps.latitude_deg, frames[i].gps.longitude_deg, frames[i].gps.altitude_m});
    sv::FrameInput input;
    input.frame = &frames[i];
    input.grey = &image->grey;
    input.camera = nominal_camera(*image);
    input.has_gnss = gnss.ok();
    if (gnss.ok()) input.gnss_enu_m = gnss.value();
    const Clock::time_point t_pose = Clock::now();
    const sv::PlacementResult placed = reconstruction->add_frame(input);
    report.time.pose_s += seconds_since(t_pose);
    std::fprintf(log, "survey: %3zu/%zu %s %s, %zu features, %zu/%zu pairs, %zu new points%s%s\n", i + 1, frames.size(),
                 frames[i].name.c_str(), sv::to_string(placed.placement), placed.features, placed.pairs_verified,
                 placed.pairs_tried, placed.new_points, placed.late_placed > 0 ? ", placed earlier frames too" : "",
                 placed.message.empty() ? "" : (": " + placed.message).c_str());
    std::fflush(log);
  }

  const Clock::time_point t_final = Clock::now();
  report.pose = reconstruction->finish();
  report.time.final_adjustment_s = seconds_since(t_final);
  const std::vector<sv::PlacedFrame> placed = reconstruction->placed_frames();
  report.frames_placed = placed.size();
  if (placed.empty()) return core::InitError{core::ErrorCode::not_found, options.images_dir.string() + ": no frame could be placed"};
  {
    std::vector<bool> is_placed(frames.size(), false);
    for (const sv::PlacedFrame& p : placed) is_placed[p.input_index] = true;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (read_ok[i] && !is_placed[i]) report.skipped.push_back(frames[i].name + ": matched no placed frame; left out");
    }
  }
  std::fprintf(log, "survey: %zu of %zu frames placed, %zu points, reprojection RMS %.2f px, GNSS residual %.2f m horizontal %.2f m vertical\n",
               placed.size(), frames.size(), report.pose.points, report.pose.reprojection_rms_px, report.pose.gnss_rms_horizontal_m,
               report.pose.gnss_rms_vertical_m);
  measure_seams(*reconstruction, placed, report);

  // --- map: DSM per frame, then orthophoto ----------------------------------------------------------
  const sv::SurveyCamera camera = reconstruction->camera();
  std::vector<double> heights_above_ground;
  const std::vector<Eigen::Vector3d> sparse = reconstruction->points();
  double ground_z = 0.0, relief_m = 0.0;  // the median tie point height, and the 2nd-98th percentile span
  {
    std::vector<double> z;
    for (const Eigen::Vector3d& p : sparse) z.push_back(p.z());
    std::sort(z.begin(), z.end());
    ground_z = z[z.size() / 2];
    relief_m = z[z.size() * 98 / 100] - z[z.size() * 2 / 100];
  }
  for (const sv::PlacedFrame& p : placed) heights_above_ground.push_back(p.T_world_camera.translation().z() - ground_z);
  std::nth_element(heights_above_ground.begin(), heights_above_ground.begin() + static_cast<std::ptrdiff_t>(heights_above_ground.size() / 2),
                   heights_above_ground.end());
  const double median_height_m = heights_above_ground[heights_above_ground.size() / 2];
  report.gsd_m = options.gsd_m > 0.0 ? options.gsd_m : std::max(0.01, std::round(100.0 * median_height_m / camera.f_px) / 100.0);
  // The footprint radius: half the image diagonal at the median height, with margin for tilt.
  const double footprint_radius_m =
      1.3 * median_height_m * 0.5 * std::hypot(camera.width_px, camera.height_px) / camera.f_px;

  const mapper::GridGeometry grid{report.gsd_m};
  const mapper::GeodeticAnchor anchor{origin_tag.latitude_deg, origin_tag.longitude_deg, origin_tag.altitude_m};
  const std::filesystem::path map_dir = options.out_dir / "map";
  std::filesystem::remove_all(map_dir, ec);
  STRATA_TRY(store, mapper::TileStore::open(map_dir, grid, anchor));
  mapper::TileMapConfig map_config;
  map_config.grid = grid;
  map_config.pool.byte_budget = options.map_budget_mib << 20;
  map_config.ortho.max_footprint_m = 2.0 * footprint_radius_m;
  // The footprint search and the occlusion march span the terrain's relief: what the tie points show,
  // with margin, rather than the mapper's mountain-proof default.
  map_config.ortho.terrain_relief_m = std::max(10.0, 3.0 * relief_m);
  // Where no DSM cell is known yet, frames drape onto the median ground height, so the orthomosaic
  // covers every placed frame's footprint (docs/survey.md says where that is flat-ground accurate).
  map_config.ortho.ground_height_m = ground_z;
  STRATA_TRY(map, mapper::TileMap::create(map_config, *store));

  sv::DensificationConfig dense_config;
  if (!options.grid_points) dense_config.max_grid_points = 0;
  sv::Densifier densifier(dense_config);
  mapper::SurfaceInterpolationConfig surface_config;
  // Farmland gives dense points in patches (bare soil and crop rows defeat the matcher): the surface
  // bridges up to max_distance_m between them, where fields are flat, rather than leaving holes.
  surface_config.search_radius_m = options.surface_bridge_m;
  surface_config.max_distance_m = options.surface_bridge_m;
  mapper::SurfaceInterpolator surface(surface_config, grid);
  std::vector<sv::DensePoint> cloud;
  std::vector<double> xs, ys, zs, vs;
  const Clock::time_point t_dense = Clock::now();
  for (std::size_t k = 0; k < placed.size(); ++k) {
    const sv::PlacedFrame& frame = placed[k];
    std::string error;
    const sv::SurveyImage* image = cache.get(frame.input_index, error);
    if (image == nullptr) continue;
    const sv::SurveyImage reference_image = *image;  // the cache may evict it while neighbours load
    sv::PosedView reference{&reference_image.grey, &reference_image.rgb, camera, frame.T_world_camera};
    // Neighbours: the nearest placed frames whose footprints can overlap this one.
    std::vector<std::pair<double, std::size_t>> by_distance;
    for (std::size_t j = 0; j < placed.size(); ++j) {
      if (j == k) continue;
      const double d = (placed[j].T_world_camera.translation() - frame.T_world_camera.translation()).head<2>().norm();
      if (d < footprint_radius_m) by_distance.emplace_back(d, j);
    }
    std::sort(by_distance.begin(), by_distance.end());
    if (by_distance.size() > static_cast<std::size_t>(dense_config.max_neighbours)) by_distance.resize(static_cast<std::size_t>(dense_config.max_neighbours));
    std::vector<sv::SurveyImage> neighbour_images;
    neighbour_images.reserve(by_distance.size());
    std::vector<sv::PosedView> neighbours;
    for (const auto& [d, j] : by_distance) {
      const sv::SurveyImage* n = cache.get(placed[j].input_index, error);
      if (n == nullptr) continue;
      neighbour_images.push_back(*n);
      neighbours.push_back({&neighbour_images.back().grey, &neighbour_images.back().rgb, camera, placed[j].T_world_camera});
    }
    const std::vector<sv::TiePoint> ties = reconstruction->tie_points(frame.input_index);
    if (!densifier.densify(reference, neighbours, ties).ok()) continue;
    const sv::DensificationResult& dense = densifier.result();
    xs.clear();
    ys.clear();
    zs.clear();
    vs.clear();
    for (const sv::DensePoint& p : dense.points) {
      xs.push_back(p.p_world.x());
      ys.push_back(p.p_world.y());
      zs.push_back(p.p_world.z());
      vs.push_back(p.variance_m2);
      cloud.push_back(p);
    }
    report.dense_grid_points += dense.counts.grid_points_kept;
    report.dense_tie_points += dense.counts.tie_points_kept;
    surface.interpolate({xs, ys, zs, vs});
    const Eigen::Vector3d c = frame.T_world_camera.translation();
    make_resident(*map, c.x(), c.y(), footprint_radius_m);
    surface.feed(*map, frames[frame.input_index].capture_time);
    report.dsm_cells += surface.counts().cells_fed;
  }
  report.dense_points = cloud.size();
  report.time.dense_s = seconds_since(t_dense);
  std::fprintf(log, "survey: %zu dense points (%zu grid, %zu tie), DSM at %.2f m\n", report.dense_points, report.dense_grid_points,
               report.dense_tie_points, report.gsd_m);
  std::fflush(log);

  const Clock::time_point t_ortho = Clock::now();
  const mapper::PinholeCamera pinhole = pinhole_of(camera);
  for (const sv::PlacedFrame& frame : placed) {
    std::string error;
    const sv::SurveyImage* image = cache.get(frame.input_index, error);
    if (image == nullptr) continue;
    const Eigen::Vector3d c = frame.T_world_camera.translation();
    make_resident(*map, c.x(), c.y(), footprint_radius_m);
    const mapper::ColorImageView view{image->rgb.width, image->rgb.height, image->rgb.width * 3, image->rgb.pixels};
    map->integrate_ortho(view, pinhole, frame.T_world_camera, frames[frame.input_index].capture_time);
  }
  report.ortho_cells = map->counters().ortho_cells_written;
  report.time.ortho_s = seconds_since(t_ortho);
  STRATA_CHECK(map->pool().flush_all_blocking());

  // --- outputs --------------------------------------------------------------------------------------
  const Clock::time_point t_export = Clock::now();
  MapLayers layers;
  layers.dsm_tif = layers.ortho_tif = layers.xyz = layers.mesh = true;
  MapExportOptions export_options;
  report.export_failures = export_map_layers(*store, options.out_dir, layers, export_options, log);
  if (const core::InitStatus s = write_cloud_ply(options.out_dir / "cloud.ply", cloud); !s.ok()) report.export_failures.push_back(s.error().message);
  if (const core::InitStatus s = write_trajectory(options.out_dir / "trajectory.tum", frames, placed); !s.ok())
    report.export_failures.push_back(s.error().message);
  report.epsg = store->georeference() ? store->georeference()->epsg() : 0;
  report.time.export_s = seconds_since(t_export);
  report.time.total_s = seconds_since(t_start);
  report.time.after_last_frame_s = seconds_since(t_last_frame);
  return report;
}

}  // namespace strata::apps
