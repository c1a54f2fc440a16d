#pragma once
// A simulated survey flight written as a camera would leave it: a folder of geotagged JPEGs, one per
// planned photo of the flight (`strata sim field --flight survey-100 --images DIR`), for
// `strata survey --images DIR` and then `strata eval map` against the same seeded world
// (docs/simulation.md, "Survey flights as image folders").
//
// The camera is the gimbal camera's renderer (sim::WorldCamera, OpenREALM's 1920 x 1200 at 1500 px)
// hard-mounted looking straight down, the image width across the track. The GPS tag is the camera's
// true position plus the simulated receiver's error (sim::GnssPositionError, standard quality by
// default), in WGS84 through the world's origin (kSimWorldOrigin; ellipsoidal heights). A truth file
// (truth/cameras.csv, in a subfolder the survey's folder scan does not read) gives each frame's true
// pose, the tagged position and the error added.
//
// Planning and the truth file are built everywhere; encoding and tagging need OpenCV and exiv2 (the
// aarch64 cross build has neither: write_sim_survey_images then says so).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "strata/apps/sim_scenario.hpp"
#include "strata/core/status.hpp"
#include "strata/estimator/geo/local_geodetic_frame.hpp"
#include "strata/sim/gnss_error_model.hpp"
#include "strata/sim/world_camera.hpp"

namespace strata::apps {

struct SimSurveyImagesOptions {
  std::filesystem::path out_dir;
  std::size_t max_frames = 0;  // 0: every planned photo; else the first max_frames of them
  std::uint64_t seed = 1;      // the world's and the flight's; the GNSS error is drawn from a stream of it
  sim::GnssQuality gnss = sim::GnssQuality::standard;
  double gnss_rate_hz = 5.0;   // the error process steps at the receiver's rate; a photo takes the last epoch's
  int jpeg_quality = 90;
  // The sensor's pixel pitch, which with the focal length in pixels gives the EXIF focal length and
  // focal-plane resolution: 5.86 um is the FLIR Blackfly 23S6C's Sony IMX249 (OpenREALM's camera).
  double pixel_pitch_um = 5.86;
};

// UTC of the flight's time zero, as the simulated GNSS receiver's clock has it (2026-12-15 12:00:00).
inline constexpr std::int64_t kSimUtcAtZero_s = 1797336000;

// One frame: when, where the camera truly was, and what its tags say.
struct SimSurveyFrame {
  std::string file;                   // "IMG_0001.jpg", ...
  double t_s = 0.0;                   // on the scenario's trajectory, rounded to the millisecond
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // optical frame, world ENU
  estimator::geo::GeodeticPoint truth;   // the camera's optical centre
  estimator::geo::GeodeticPoint tagged;  // truth + the GNSS error
  Eigen::Vector3d gnss_error_enu_m = Eigen::Vector3d::Zero();
  // The airframe's attitude (FRD in NED), as senseFly's XMP RollAngle, PitchAngle, Heading give it.
  double roll_deg = 0.0, pitch_deg = 0.0, heading_deg = 0.0;
};

// The camera the frames are rendered with: the world's gimbal camera renderer, fixed nadir.
sim::WorldCameraConfig sim_survey_camera(const SimScenario& scenario);

// The frames of a survey flight (fails for a flight without planned photos, naming it).
core::InitResult<std::vector<SimSurveyFrame>> plan_sim_survey_frames(const SimScenario& scenario,
                                                                      const sim::WorldCameraConfig& camera,
                                                                      const SimSurveyImagesOptions& options);

// truth/cameras.csv: '#' comment lines (world, seed, frames, camera, GNSS model), then one CSV row
// per frame (docs/simulation.md gives the columns).
core::InitStatus write_sim_survey_truth(const std::filesystem::path& path, const SimScenario& scenario,
                                        const sim::WorldCameraConfig& camera, const SimSurveyImagesOptions& options,
                                        const std::vector<SimSurveyFrame>& frames);

bool sim_survey_images_available();

struct SimSurveyImagesSummary {
  std::size_t frames = 0;
  std::uint64_t bytes = 0;               // JPEGs, tags included
  double gnss_rms_horizontal_m = 0.0;    // of the error added, over the frames
  double gnss_rms_vertical_m = 0.0;
  std::filesystem::path truth_path;
};

// Plans, renders, encodes and tags every frame into options.out_dir (created), then the truth file.
// Progress lines go to `log`. Fails naming the file that could not be written.
core::InitResult<SimSurveyImagesSummary> write_sim_survey_images(const SimScenario& scenario,
                                                                 const SimSurveyImagesOptions& options, std::FILE* log);

}  // namespace strata::apps
