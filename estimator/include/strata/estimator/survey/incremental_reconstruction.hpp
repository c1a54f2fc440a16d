#pragma once
// The pose stage of the survey pipeline: frames arrive one at a time, as in flight, and each is placed
// by structure from motion against the frames already placed (docs/survey.md):
//  1. features (SIFT by default; ORB, AKAZE) and matches against the placed frames nearest by GNSS
//     (the next strip of a lawnmower pattern overlaps too), verified by RANSAC on the essential matrix;
//  2. the pose by PnP-RANSAC on the matches that reach triangulated points, or from the verified
//     relative motion scaled by the GNSS baseline when too few do (the first pair bootstraps this way,
//     with the first camera nadir and the motion along the GNSS track);
//  3. new points triangulated from the widest-angle pair of their observations;
//  4. a sliding-window bundle adjustment of the newest frames against the rest held fixed, with the
//     GNSS positions as priors;
//  5. the georeference (OpenREALM §3.2): Umeyama's similarity from the camera centres to GNSS, fitted
//     once the GNSS positions span a plane (robustly: centres far off their fixes are left out), then
//     refined by the GNSS priors of every adjustment (`refined`) or kept, the block visual-only from
//     then on (`fixed`).
// A frame that matches nothing waits (max_pending) and is retried against the frames placed after it.
// finish() adjusts the whole survey once, with self-calibration of focal length and radial distortion
// (also done over the block at early_calibration_frames and three times that, for what is mapped in flight).
//
// A background task, not the real-time path: OpenCV and Ceres allocate. The work per frame is bounded
// by max_features, max_pairs and window_frames; the memory grows with the frames kept (max_frames).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "strata/core/status.hpp"
#include "strata/estimator/stereo/stereo_frontend.hpp"
#include "strata/estimator/survey/georeference.hpp"
#include "strata/estimator/survey/posed_view.hpp"

namespace strata::estimator::survey {

enum class GeoreferenceMode : std::uint8_t { refined, fixed };
const char* to_string(GeoreferenceMode mode);
bool parse_georeference_mode(const std::string& text, GeoreferenceMode& out);

struct ReconstructionConfig {
  stereo::FeatureKind features = stereo::FeatureKind::sift;
  std::size_t max_features = 6000;
  double ratio = 0.8;                    // Lowe's ratio test
  std::size_t max_pairs = 6;             // placed frames each new frame is matched against
  double max_pair_distance_m = 0.0;      // GNSS distance beyond which two frames cannot overlap; 0: 1.5 footprints
  std::size_t min_inliers = 25;          // a verified pair
  double ransac_threshold_px = 2.0;
  std::size_t min_pnp_points = 20;
  double max_reprojection_px = 4.0;      // an observation farther off is an outlier
  double min_triangulation_deg = 2.0;
  double max_depth_ratio = 3.0;          // a point deeper than this times the camera's height is a mismatch
  std::size_t window_frames = 8;
  double gnss_sigma_horizontal_m = 3.0;  // consumer GNSS
  double gnss_sigma_vertical_m = 5.0;
  GeoreferenceMode georeference = GeoreferenceMode::refined;
  std::size_t georeference_min_frames = 5;
  double georeference_min_spread_m = 15.0;
  double max_tilt_deg = 40.0;            // a placement looking farther from nadir is wrong
  double gnss_gate_m = 25.0;             // and so is one farther from its GNSS fix
  bool self_calibrate = true;            // f, k1, k2 in the final adjustment
  std::size_t early_calibration_frames = 12;  // and over the whole block at this many frames and 3x it
  double focal_prior_sigma = 0.03;       // relative: the EXIF focal length holds f where geometry cannot
  std::size_t global_adjustment_every = 24;  // frames between whole-block adjustments in flight (0: none)
  std::size_t max_frames = 5000;
  std::size_t max_pending = 8;           // unplaced frames kept to retry against later ones
};

struct FrameInput {
  const Image8* grey = nullptr;
  SurveyCamera camera;               // nominal, for this image's size
  Eigen::Vector3d gnss_enu_m = Eigen::Vector3d::Zero();
  bool has_gnss = false;
};

enum class FramePlacement : std::uint8_t {
  placed_pnp,        // by PnP on triangulated points
  placed_relative,   // from a verified relative motion (bootstrap, or too few points reached)
  first_frame,       // held until the next frame bootstraps the map with it
  no_features,       // skipped
  no_match,          // skipped: no placed frame verified a match
  pose_failed,       // skipped: matches but no consistent pose
  capacity,          // skipped: max_frames reached
};
const char* to_string(FramePlacement placement);
inline bool is_placed(FramePlacement p) {
  return p == FramePlacement::placed_pnp || p == FramePlacement::placed_relative || p == FramePlacement::first_frame;
}

struct PlacementResult {
  FramePlacement placement = FramePlacement::no_match;
  std::size_t features = 0;
  std::size_t pairs_tried = 0, pairs_verified = 0;
  std::size_t pnp_correspondences = 0, pnp_inliers = 0;
  std::size_t new_points = 0;
  std::size_t late_placed = 0;     // earlier unplaced frames that this one let place
  double window_rms_px = 0.0;      // the sliding window's reprojection RMS after adjustment
  bool georeference_refit = false;
  std::string message;             // why a frame was skipped
};

struct FinishReport {
  std::size_t frames_placed = 0;
  std::size_t points = 0;
  std::size_t observations = 0;
  double reprojection_rms_px = 0.0;
  double initial_rms_px = 0.0;
  int iterations = 0;
  SurveyCamera camera;             // after self-calibration
  // Camera centres against their GNSS tags in the ENU frame (no further fit).
  double gnss_rms_horizontal_m = 0.0, gnss_rms_vertical_m = 0.0, gnss_max_horizontal_m = 0.0;
  GeoreferenceFit georeference;    // the last Umeyama fit
};

// One placed frame: its index in the order add_frame saw it, and its view in the world.
struct PlacedFrame {
  std::size_t input_index = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gnss_enu_m = Eigen::Vector3d::Zero();
  bool has_gnss = false;
};

class IncrementalReconstruction {
 public:
  virtual ~IncrementalReconstruction() = default;
  virtual PlacementResult add_frame(const FrameInput& input) = 0;
  virtual FinishReport finish() = 0;

  virtual std::vector<PlacedFrame> placed_frames() const = 0;
  virtual SurveyCamera camera() const = 0;  // the current (shared) camera at the input scale
  virtual std::vector<TiePoint> tie_points(std::size_t input_index) const = 0;
  virtual std::vector<Eigen::Vector3d> points() const = 0;  // every triangulated point
};

// False in a build without OpenCV or Ceres, where create_reconstruction() says so.
bool survey_reconstruction_available();
core::InitResult<std::unique_ptr<IncrementalReconstruction>> create_reconstruction(const ReconstructionConfig& config);

}  // namespace strata::estimator::survey
