#pragma once
// `strata survey`: a folder of geotagged aerial frames, taken in capture order as if they arrived in
// flight, through the survey stages (docs/survey.md): the pose stage (estimator/survey's incremental
// reconstruction, georeferenced to GNSS), densification of every placed frame against its overlapping
// neighbours, a DSM per frame by inverse-distance weighting fused into the tile map's elevation layer,
// orthorectification and mosaicing into its orthophoto layer, then the exports and a report.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/incremental_reconstruction.hpp"

namespace strata::apps {

struct SurveyOptions {
  std::filesystem::path images_dir;
  std::filesystem::path out_dir;
  double gsd_m = 0.0;            // map resolution; 0: the median ground sampling distance of the work images
  double realtime_fps = 0.0;     // > 0: frames are released at this rate (as a camera would give them)
  int work_width_px = 900;       // every stage works on frames resampled to this width
  bool grid_points = true;       // densification's grid points (000_… §III); false: tie points only
  double surface_bridge_m = 10.0;  // the per-frame DSM interpolates across gaps up to this wide
  bool remap = false;            // map every frame after the final adjustment instead of in flight
  std::size_t map_budget_mib = 256;
  estimator::survey::ReconstructionConfig reconstruction;
};

struct SurveyStageTimes {
  double input_s = 0.0;          // reading and resampling the images
  double pose_s = 0.0;           // features, matching, placement and window adjustments
  double final_adjustment_s = 0.0;
  double dense_s = 0.0;          // densification and the per-frame DSM
  double ortho_s = 0.0;
  double export_s = 0.0;
  double total_s = 0.0;
  double after_last_frame_s = 0.0;  // from the last frame's arrival to finished exports
};

struct SurveyReport {
  std::size_t images_found = 0;
  std::size_t frames_read = 0;
  std::size_t frames_placed = 0;
  std::size_t mapped_in_flight = 0;          // frames mapped before the last frame arrived
  double in_flight_shift_rms_m = 0.0;        // how far the final adjustment moved them since
  std::vector<std::string> skipped;         // "<file>: why", input and pose stage alike
  estimator::survey::FinishReport pose;
  double seam_rms_m = 0.0;                  // ground misalignment between overlapping frames' rays
  double seam_median_m = 0.0, seam_p95_m = 0.0;
  std::size_t seam_samples = 0;
  std::size_t dense_points = 0;
  std::size_t dense_grid_points = 0, dense_tie_points = 0;
  std::size_t dense_height_outliers = 0;    // far off their frame's median height: left out
  std::size_t dsm_cells = 0, ortho_cells = 0;   // cell updates fed to the tile map
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  std::size_t mesh_view_textured = 0, mesh_views = 0;  // faces textured from a source frame, and the frames
  double dsm_area_m2 = 0.0, ortho_area_m2 = 0.0;  // covered by the exported DSM and orthomosaic
  double gsd_m = 0.0;
  int epsg = 0;
  std::vector<std::string> export_failures;
  SurveyStageTimes time;
};

// Runs the whole survey; progress lines to `log`. Fails only when nothing can be made (no readable
// folder, no frame placed, the output not writable); skipped frames and failed exports are reported.
core::InitResult<SurveyReport> run_survey(const SurveyOptions& options, std::FILE* log);

// report.json and report.md in the output folder.
core::InitStatus write_survey_report(const SurveyOptions& options, const SurveyReport& report);

}  // namespace strata::apps
