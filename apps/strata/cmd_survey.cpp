// strata survey --images DIR --out DIR: a folder of geotagged aerial JPEGs through the survey
// pipeline (docs/survey.md), in capture order as if they arrived in flight. Exit 0 when the survey
// was made (skipped frames and failed exports are reported in report.md), 1 when nothing could be
// made, 2 on usage errors.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "commands.hpp"
#include "strata/apps/survey_pipeline.hpp"

namespace strata::cli {

namespace {

namespace sv = estimator::survey;

int usage(FILE* out) {
  std::fputs(
      "usage: strata survey --images DIR --out DIR [--gsd M] [--realtime FPS] [--features sift|orb|akaze]\n"
      "                     [--georeference refined|fixed] [--width PX] [--no-grid-points] [--remap]\n"
      "                     [--max-features N]\n"
      "Places every geotagged frame of DIR (EXIF GPS, focal length and sensor size; senseFly or DJI XMP\n"
      "attitude), densifies it, and writes into --out: dsm.tif and ortho.tif (Cloud-Optimized GeoTIFF, UTM),\n"
      "tiles/ (XYZ web tiles), mesh.obj with its texture, cloud.ply, trajectory.tum, report.md and report.json.\n"
      "  --gsd             map resolution in metres (default: the frames' median ground sampling distance)\n"
      "  --realtime        release frames at this rate, as a camera would (default: as fast as possible)\n"
      "  --features        detector and descriptor (default sift; akaze stands in for SURF)\n"
      "  --georeference    refined (GNSS in every adjustment, default) or fixed (one Umeyama fit, then visual)\n"
      "  --width           every stage works on frames resampled to this width (default 900)\n"
      "  --no-grid-points  densify with the tie points only (the VSLAM paper's comparison)\n"
      "  --remap           map every frame after the final adjustment, not each as the window leaves it\n"
      "  --max-features    per frame (default 6000)\n"
      "See docs/survey.md.\n",
      out);
  return out == stdout ? 0 : 2;
}

bool positive_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && out > 0.0;
}

}  // namespace

int cmd_survey(int argc, char** argv) {
  apps::SurveyOptions options;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    double value = 0.0;
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if (arg == "--no-grid-points") {
      options.grid_points = false;
    } else if (arg == "--remap") {
      options.remap = true;
    } else if (arg == "--images" && has_value) {
      options.images_dir = argv[++i];
    } else if (arg == "--out" && has_value) {
      options.out_dir = argv[++i];
    } else if (arg == "--gsd" && has_value && positive_number(argv[i + 1], value)) {
      options.gsd_m = value;
      ++i;
    } else if (arg == "--realtime" && has_value && positive_number(argv[i + 1], value)) {
      options.realtime_fps = value;
      ++i;
    } else if (arg == "--width" && has_value && positive_number(argv[i + 1], value) && value >= 64.0) {
      options.work_width_px = static_cast<int>(value);
      ++i;
    } else if (arg == "--max-features" && has_value && positive_number(argv[i + 1], value)) {
      options.reconstruction.max_features = static_cast<std::size_t>(value);
      ++i;
    } else if (arg == "--features" && has_value) {
      if (!estimator::stereo::parse_feature_kind(argv[++i], options.reconstruction.features)) {
        std::fprintf(stderr, "survey: --features: '%s' is not sift, orb or akaze\n", argv[i]);
        return 2;
      }
    } else if (arg == "--georeference" && has_value) {
      if (!sv::parse_georeference_mode(argv[++i], options.reconstruction.georeference)) {
        std::fprintf(stderr, "survey: --georeference: '%s' is not refined or fixed\n", argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "survey: bad or incomplete argument '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (options.images_dir.empty() || options.out_dir.empty()) return usage(stderr);
  auto report = apps::run_survey(options, stdout);
  if (!report.ok()) {
    std::fprintf(stderr, "survey: %s\n", report.error().message.c_str());
    return 1;
  }
  if (const core::InitStatus written = apps::write_survey_report(options, report.value()); !written.ok()) {
    std::fprintf(stderr, "survey: %s\n", written.error().message.c_str());
    return 1;
  }
  const apps::SurveyReport& r = report.value();
  std::printf("survey: %zu of %zu images placed; reprojection %.2f px, GNSS residual %.2f m, seams %.3f m; %.1f s in all, "
              "%.1f s from the last frame to the exports; see %s\n",
              r.frames_placed, r.images_found, r.pose.reprojection_rms_px, r.pose.gnss_rms_horizontal_m, r.seam_rms_m, r.time.total_s,
              r.time.after_last_frame_s, (options.out_dir / "report.md").c_str());
  return 0;
}

}  // namespace strata::cli
