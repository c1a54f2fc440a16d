// report.json and report.md of `strata survey`: the counts the VSLAM paper reports (steps, points,
// faces come from the mesh export's line), the accuracy figures that need no ground truth
// (reprojection, GNSS residuals, seams) and the time of each stage.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "strata/apps/run_summary_json.hpp"
#include "strata/apps/survey_pipeline.hpp"

namespace strata::apps {

namespace {

std::string number(double v, int decimals = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace

core::InitStatus write_survey_report(const SurveyOptions& options, const SurveyReport& r) {
  namespace sv = estimator::survey;
  const auto json_path = options.out_dir / "report.json";
  const auto md_path = options.out_dir / "report.md";
  {
    std::ofstream j(json_path);
    if (!j) return core::InitError{core::ErrorCode::io_error, json_path.string() + ": cannot create"};
    j << "{\n";
    j << "  \"images\": " << json_quote(options.images_dir.string()) << ",\n";
    j << "  \"images_found\": " << r.images_found << ",\n  \"frames_read\": " << r.frames_read << ",\n";
    j << "  \"frames_placed\": " << r.frames_placed << ",\n";
    j << "  \"mapped_in_flight\": " << r.mapped_in_flight << ",\n  \"in_flight_shift_rms_m\": " << number(r.in_flight_shift_rms_m) << ",\n";
    j << "  \"features\": " << json_quote(estimator::stereo::to_string(options.reconstruction.features)) << ",\n";
    j << "  \"georeference\": " << json_quote(sv::to_string(options.reconstruction.georeference)) << ",\n";
    j << "  \"grid_points\": " << (options.grid_points ? "true" : "false") << ",\n";
    j << "  \"work_width_px\": " << options.work_width_px << ",\n";
    j << "  \"sparse_points\": " << r.pose.points << ",\n  \"observations\": " << r.pose.observations << ",\n";
    j << "  \"reprojection_rms_px\": " << number(r.pose.reprojection_rms_px) << ",\n";
    j << "  \"camera\": {\"f_px\": " << number(r.pose.camera.f_px) << ", \"k1\": " << number(r.pose.camera.k1, 5)
      << ", \"k2\": " << number(r.pose.camera.k2, 5) << ", \"width_px\": " << r.pose.camera.width_px << "},\n";
    j << "  \"gnss_residual_m\": {\"rms_horizontal\": " << number(r.pose.gnss_rms_horizontal_m) << ", \"rms_vertical\": "
      << number(r.pose.gnss_rms_vertical_m) << ", \"max_horizontal\": " << number(r.pose.gnss_max_horizontal_m) << "},\n";
    j << "  \"seam_m\": {\"rms\": " << number(r.seam_rms_m) << ", \"median\": " << number(r.seam_median_m) << ", \"p95\": "
      << number(r.seam_p95_m) << ", \"rays\": " << r.seam_samples << "},\n";
    j << "  \"dense_points\": " << r.dense_points << ",\n  \"dense_grid_points\": " << r.dense_grid_points
      << ",\n  \"dense_tie_points\": " << r.dense_tie_points << ",\n  \"dense_height_outliers\": " << r.dense_height_outliers << ",\n";
    j << "  \"dsm_cells_fed\": " << r.dsm_cells << ",\n  \"ortho_cells_written\": " << r.ortho_cells << ",\n";
    j << "  \"mesh\": {\"vertices\": " << r.mesh_vertices << ", \"faces\": " << r.mesh_triangles << ", \"faces_textured_from_frames\": " << r.mesh_view_textured
    << ", \"texture_frames\": " << r.mesh_views << "},\n";
    j << "  \"coverage_m2\": {\"dsm\": " << number(r.dsm_area_m2, 0) << ", \"ortho\": " << number(r.ortho_area_m2, 0) << "},\n";
    j << "  \"gsd_m\": " << number(r.gsd_m) << ",\n  \"epsg\": " << r.epsg << ",\n";
    j << "  \"seconds\": {\"input\": " << number(r.time.input_s) << ", \"pose\": " << number(r.time.pose_s)
      << ", \"final_adjustment\": " << number(r.time.final_adjustment_s) << ", \"dense\": " << number(r.time.dense_s)
      << ", \"ortho\": " << number(r.time.ortho_s) << ", \"export\": " << number(r.time.export_s)
      << ", \"total\": " << number(r.time.total_s) << ", \"after_last_frame\": " << number(r.time.after_last_frame_s) << "},\n";
    j << "  \"skipped\": [";
    for (std::size_t i = 0; i < r.skipped.size(); ++i) j << (i ? ", " : "") << json_quote(r.skipped[i]);
    j << "],\n  \"export_failures\": [";
    for (std::size_t i = 0; i < r.export_failures.size(); ++i) j << (i ? ", " : "") << json_quote(r.export_failures[i]);
    j << "]\n}\n";
    if (!j) return core::InitError{core::ErrorCode::io_error, json_path.string() + ": write failed"};
  }
  std::ofstream m(md_path);
  if (!m) return core::InitError{core::ErrorCode::io_error, md_path.string() + ": cannot create"};
  m << "# Survey report\n\n";
  m << "Images: `" << options.images_dir.string() << "`; " << r.images_found << " found, " << r.frames_read << " read, "
    << r.frames_placed << " placed.\n\n";
  m << "| figure | value |\n|---|---|\n";
  m << "| frames mapped in flight | " << r.mapped_in_flight << " (moved " << number(r.in_flight_shift_rms_m, 3)
    << " m RMS by the final adjustment since) |\n";
  m << "| features / georeference | " << estimator::stereo::to_string(options.reconstruction.features) << " / "
    << sv::to_string(options.reconstruction.georeference) << " |\n";
  m << "| sparse points (observations) | " << r.pose.points << " (" << r.pose.observations << ") |\n";
  m << "| reprojection RMS | " << number(r.pose.reprojection_rms_px, 2) << " px at " << options.work_width_px << " px width |\n";
  m << "| self-calibrated camera | f " << number(r.pose.camera.f_px, 1) << " px, k1 " << number(r.pose.camera.k1, 4) << ", k2 "
    << number(r.pose.camera.k2, 4) << " |\n";
  m << "| camera centres vs GNSS tags | " << number(r.pose.gnss_rms_horizontal_m, 2) << " m horizontal RMS (max "
    << number(r.pose.gnss_max_horizontal_m, 2) << " m), " << number(r.pose.gnss_rms_vertical_m, 2) << " m vertical RMS |\n";
  m << "| misalignment at seams (ground) | " << number(r.seam_rms_m, 3) << " m RMS, median " << number(r.seam_median_m, 3)
    << " m, 95 % within " << number(r.seam_p95_m, 3) << " m, over " << r.seam_samples << " rays |\n";
  m << "| dense points (grid / tie; height outliers left out) | " << r.dense_points << " (" << r.dense_grid_points << " / "
    << r.dense_tie_points << "; " << r.dense_height_outliers << ") |\n";
  m << "| mesh (the VSLAM paper's points and faces) | " << r.mesh_vertices << " vertices, " << r.mesh_triangles << " faces |\n";
  m << "| mesh texture | " << r.mesh_view_textured << " faces from " << r.mesh_views << " frames, the rest from the orthomosaic |\n";
  m << "| covered by the DSM / orthomosaic | " << number(r.dsm_area_m2 / 1e4, 2) << " ha / " << number(r.ortho_area_m2 / 1e4, 2) << " ha |\n";
  m << "| DSM / orthophoto cell updates | " << r.dsm_cells << " / " << r.ortho_cells << " at " << number(r.gsd_m, 2) << " m, EPSG:" << r.epsg << " |\n";
  m << "\n## Time per stage (s)\n\n| input | pose | final adjustment | dense + DSM | ortho | export | total | last frame to exports |\n"
    << "|---|---|---|---|---|---|---|---|\n| " << number(r.time.input_s, 1) << " | " << number(r.time.pose_s, 1) << " | "
    << number(r.time.final_adjustment_s, 1) << " | " << number(r.time.dense_s, 1) << " | " << number(r.time.ortho_s, 1) << " | "
    << number(r.time.export_s, 1) << " | " << number(r.time.total_s, 1) << " | " << number(r.time.after_last_frame_s, 1) << " |\n";
  m << "\nOutputs: `dsm.tif`, `ortho.tif` (Cloud-Optimized GeoTIFF), `tiles/` (XYZ), `mesh.obj`, `cloud.ply`, `trajectory.tum`.\n";
  if (std::filesystem::exists(options.out_dir / "ortho_thumbnail.png")) {
    m << "\n| orthomosaic | DSM (grey: mean +/- 3 sigma) |\n|---|---|\n| ![orthomosaic](ortho_thumbnail.png) | ![DSM](dsm_thumbnail.png) |\n";
  }
  if (!r.skipped.empty()) {
    m << "\n## Skipped\n\n";
    for (const std::string& s : r.skipped) m << "- " << s << "\n";
  }
  if (!r.export_failures.empty()) {
    m << "\n## Exports that failed\n\n";
    for (const std::string& s : r.export_failures) m << "- " << s << "\n";
  }
  if (!m) return core::InitError{core::ErrorCode::io_error, md_path.string() + ": write failed"};
  return core::Ok{};
}

}  // namespace strata::apps
