#include "strata/apps/survey_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <thread>
#include <tuple>

#include "strata/apps/map_exports.hpp"
#include "strata/apps/survey_view_texturer.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/geo/local_geodetic_frame.hpp"
#include "strata/estimator/survey/image_folder.hpp"
#include "strata/mapper/export/thumbnail_export.hpp"
#include "strata/mapper/tile_store.hpp"
#include "stage_clock.hpp"
#include "survey_image_cache.hpp"
#include "survey_jpeg.hpp"
#include "survey_map_builder.hpp"

namespace strata::apps {

namespace {

namespace sv = estimator::survey;
using Clock = StageClock;

sv::SurveyCamera nominal_camera(const sv::SurveyImage& image) {
  sv::SurveyCamera c;
  c.width_px = image.grey.width;
  c.height_px = image.grey.height;
  c.f_px = image.camera.focal_px;
  c.cx_px = (c.width_px - 1) / 2.0;
  c.cy_px = (c.height_px - 1) / 2.0;
  return c;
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

// The mesh's texture images: each frame at the work width, written as it is mapped (it is decoded then
// anyway), the rest at the export.
class MeshViewImages {
 public:
  MeshViewImages(const std::vector<sv::SurveyFrame>& frames, const std::filesystem::path& dir, SurveyImageCache& cache)
      : dir_(dir), cache_(cache), written_(frames.size(), false) {
    std::vector<std::string> frame_names;
    for (const sv::SurveyFrame& f : frames) frame_names.push_back(f.name);
    names_ = survey_view_image_names(frame_names);
  }
  const std::vector<std::string>& names() const { return names_; }

  core::InitStatus write(std::size_t input_index, const std::filesystem::path& path) {
    if (written_[input_index] && path == dir_ / names_[input_index]) return core::Ok{};
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) return core::InitError{core::ErrorCode::io_error, path.parent_path().string() + ": cannot create: " + ec.message()};
    std::string error;
    const sv::SurveyImage* image = cache_.get(input_index, error);
    if (image == nullptr) return core::InitError{core::ErrorCode::io_error, error};
    STRATA_CHECK(write_jpeg(image->rgb.empty() ? image->grey : image->rgb, path));
    written_[input_index] = path == dir_ / names_[input_index];
    return core::Ok{};
  }
  // In flight: a failure is logged and left for the export to retry (and report).
  void write_in_flight(std::size_t input_index, std::FILE* log) {
    const core::InitStatus s = write(input_index, dir_ / names_[input_index]);
    if (!s.ok()) std::fprintf(log, "survey: mesh texture: %s (retried at the export)\n", s.error().message.c_str());
  }

 private:
  std::filesystem::path dir_;
  SurveyImageCache& cache_;
  std::vector<std::string> names_;
  std::vector<bool> written_;
};

// The mesh's faces textured from the frames (at the work width, as placed): the footprints are found
// at the dense cloud's median height, widened by the cloud's height range (1st to 99th percentile).
SurveyViewTexturer view_texturer(const std::vector<sv::PlacedFrame>& placed, const sv::SurveyCamera& camera,
                                 const std::vector<sv::DensePoint>& cloud, MeshViewImages& images) {
  std::vector<double> z_m;
  z_m.reserve(cloud.size());
  for (const sv::DensePoint& p : cloud) z_m.push_back(p.p_world.z());
  double ground_m = 0.0, relief_m = 10.0;
  if (!z_m.empty()) {
    std::sort(z_m.begin(), z_m.end());
    ground_m = z_m[z_m.size() / 2];
    relief_m = std::max(relief_m, z_m[z_m.size() * 99 / 100] - z_m[z_m.size() / 100]);
  }
  return SurveyViewTexturer(placed, camera, images.names(), ground_m, relief_m,
                            [&images](std::size_t input_index, const std::filesystem::path& path) { return images.write(input_index, path); });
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

  // --- pose stage: frames one at a time, paced when asked; frames mapped as the window leaves them -
  STRATA_TRY(reconstruction, sv::create_reconstruction(options.reconstruction));
  SurveyImageCache cache(frames, options.work_width_px, 16);
  MeshViewImages view_images(frames, options.out_dir / "mesh_views", cache);  // the folder mesh.obj's export uses
  const mapper::GeodeticAnchor anchor{origin_tag.latitude_deg, origin_tag.longitude_deg, origin_tag.altitude_m};
  const std::filesystem::path map_dir = options.out_dir / "map";
  std::unique_ptr<SurveyMapBuilder> builder;
  std::vector<bool> read_ok(frames.size(), false), mapped(frames.size(), false);
  std::vector<Eigen::Vector3d> mapped_centre(frames.size(), Eigen::Vector3d::Zero());
  // A frame is mapped once this many frames were placed after it (the window no longer moves it), and
  // nothing before the block's last in-flight self-calibration (3x early_calibration_frames): a focal
  // length that changes by 2 % after frames were mapped would step their heights by 1.4 m at 70 m.
  const std::size_t settle_frames = 2 * options.reconstruction.window_frames;
  const std::size_t first_map_at = std::max(settle_frames + 1, 3 * options.reconstruction.early_calibration_frames + 1);
  const auto map_settled = [&](bool all) -> core::InitStatus {
    const std::vector<sv::PlacedFrame> placed = reconstruction->placed_frames();
    if (!builder) {
      SurveyMapSettings settings;
      if ((!all && placed.size() < first_map_at) || !survey_map_settings(*reconstruction, options, settings)) return core::Ok{};
      STRATA_TRY(created, SurveyMapBuilder::create(options, settings, anchor, map_dir));
      builder = std::move(created);
    }
    for (std::size_t k = 0; k < placed.size(); ++k) {
      const std::size_t i = placed[k].input_index;
      if (mapped[i] || (!all && k + settle_frames >= placed.size())) continue;
      builder->map_frame(placed[k], placed, *reconstruction, cache, frames[i].capture_time);
      view_images.write_in_flight(i, log);
      mapped[i] = true;
      mapped_centre[i] = placed[k].T_world_camera.translation();
    }
    return core::Ok{};
  };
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
    if (!options.remap) STRATA_CHECK(map_settled(false));
  }
  report.mapped_in_flight = static_cast<std::size_t>(std::count(mapped.begin(), mapped.end(), true));

  const Clock::time_point t_final = Clock::now();
  report.pose = reconstruction->finish();
  report.time.final_adjustment_s = seconds_since(t_final);
  const std::vector<sv::PlacedFrame> placed = reconstruction->placed_frames();
  report.frames_placed = placed.size();
  if (placed.empty()) return core::InitError{core::ErrorCode::not_found, options.images_dir.string() + ": no frame could be placed"};
  {
    std::vector<bool> is_placed(frames.size(), false);
    double shift2 = 0.0;
    for (const sv::PlacedFrame& p : placed) {
      is_placed[p.input_index] = true;
      if (mapped[p.input_index]) shift2 += (p.T_world_camera.translation() - mapped_centre[p.input_index]).squaredNorm();
    }
    if (report.mapped_in_flight > 0) report.in_flight_shift_rms_m = std::sqrt(shift2 / static_cast<double>(report.mapped_in_flight));
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (read_ok[i] && !is_placed[i]) report.skipped.push_back(frames[i].name + ": matched no placed frame; left out");
    }
  }
  std::fprintf(log, "survey: %zu of %zu frames placed, %zu points, reprojection RMS %.2f px, GNSS residual %.2f m horizontal %.2f m vertical\n",
               placed.size(), frames.size(), report.pose.points, report.pose.reprojection_rms_px, report.pose.gnss_rms_horizontal_m,
               report.pose.gnss_rms_vertical_m);
  measure_seams(*reconstruction, placed, report);

  // --- the frames still in the window (or, with remap, all of them) with the final poses -------------
  STRATA_CHECK(map_settled(true));
  if (!builder) return core::InitError{core::ErrorCode::not_found, options.images_dir.string() + ": no point to map"};
  const SurveyMapCounts& counts = builder->counts();
  report.gsd_m = builder->settings().gsd_m;
  report.dense_points = counts.dense_points;
  report.dense_grid_points = counts.grid_points;
  report.dense_tie_points = counts.tie_points;
  report.dense_height_outliers = counts.height_outliers;
  report.dsm_cells = counts.dsm_cells;
  report.ortho_cells = builder->ortho_cells();
  report.time.dense_s = counts.dense_s;
  report.time.ortho_s = counts.ortho_s;
  std::fprintf(log, "survey: %zu dense points (%zu grid, %zu tie), DSM at %.2f m; %zu frames mapped in flight\n", report.dense_points,
               report.dense_grid_points, report.dense_tie_points, report.gsd_m, report.mapped_in_flight);
  std::fflush(log);
  STRATA_CHECK(builder->flush());
  mapper::TileStore& store = builder->store();
  const std::vector<sv::DensePoint>& cloud = builder->cloud();

  // --- outputs --------------------------------------------------------------------------------------
  const Clock::time_point t_export = Clock::now();
  MapLayers layers;
  layers.dsm_tif = layers.ortho_tif = layers.xyz = layers.mesh = true;
  MapExportOptions export_options;
  const SurveyViewTexturer texturer = view_texturer(placed, reconstruction->camera(), cloud, view_images);
  export_options.mesh.view_texturer = &texturer;
  MapExportSummary summary;
  report.export_failures = export_map_layers(store, options.out_dir, layers, export_options, log, &summary);
  report.mesh_vertices = summary.mesh_vertices;
  report.mesh_triangles = summary.mesh_triangles;
  report.mesh_view_textured = summary.mesh_view_textured;
  report.mesh_views = summary.mesh_views;
  report.dsm_area_m2 = static_cast<double>(summary.dsm_valid_px) * summary.pixel_area_m2;
  report.ortho_area_m2 = static_cast<double>(summary.ortho_valid_px) * summary.pixel_area_m2;
  if (const core::InitStatus s = write_cloud_ply(options.out_dir / "cloud.ply", cloud); !s.ok()) report.export_failures.push_back(s.error().message);
  if (const core::InitStatus s = write_trajectory(options.out_dir / "trajectory.tum", frames, placed); !s.ok())
    report.export_failures.push_back(s.error().message);
  for (const auto& [tif, png, kind] : {std::tuple{"ortho.tif", "ortho_thumbnail.png", mapper::ThumbnailKind::orthophoto},
                                       std::tuple{"dsm.tif", "dsm_thumbnail.png", mapper::ThumbnailKind::elevation}}) {
    if (!std::filesystem::exists(options.out_dir / tif)) continue;  // its export failed, and says why
    const core::InitStatus s = mapper::export_thumbnail_png(options.out_dir / tif, options.out_dir / png, kind);
    if (!s.ok()) report.export_failures.push_back(s.error().message);
  }
  report.epsg = store.georeference() ? store.georeference()->epsg() : 0;
  report.time.export_s = seconds_since(t_export);
  report.time.total_s = seconds_since(t_start);
  report.time.after_last_frame_s = seconds_since(t_last_frame);
  return report;
}

}  // namespace strata::apps
