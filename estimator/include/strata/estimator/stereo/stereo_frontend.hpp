#pragma once
// The stereo front end of one rectified pair per frame: features (SIFT by default, as the VSLAM paper;
// ORB; AKAZE in place of the paper's SURF, which is patented and absent from Debian's OpenCV), stereo
// matches and their landmarks (stereo_matching.hpp), and the tracking of the previous frame's
// landmarks with the relative motion (temporal_tracking.hpp).
//
// OpenCV is an optional dependency of the estimator: without it (the aarch64 cross build)
// stereo_frontend_available() is false and create_stereo_frontend() reports that. What allocates per
// frame: OpenCV's PNG decoder and its detectors and descriptor extractors (keypoint vectors,
// descriptor matrices, image pyramids). Strata's own stages (rectification of keypoints, matching,
// triangulation, association, RANSAC) work in buffers reserved by create_stereo_frontend() for
// max_features. The header carries no OpenCV types, so callers need no OpenCV.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/estimator/stereo/stereo_matching.hpp"
#include "strata/estimator/stereo/temporal_tracking.hpp"

namespace strata::estimator::stereo {

enum class FeatureKind : std::uint8_t { sift, orb, akaze };
const char* to_string(FeatureKind kind);
bool parse_feature_kind(std::string_view text, FeatureKind& out);

struct StereoFrontendConfig {
  FeatureKind features = FeatureKind::sift;
  std::size_t max_features = 1000;  // per image, the strongest kept
  StereoMatchConfig matching;
  TrackingConfig tracking;
};

// An 8-bit grey image in caller memory.
struct GrayImageView {
  const std::uint8_t* pixels = nullptr;
  int width_px = 0, height_px = 0;
  std::size_t stride_bytes = 0;
};

struct StereoFrameReport {
  core::Timestamp t;
  std::size_t features_left = 0, features_right = 0;
  StereoMatchStats stereo;
  bool has_previous = false;  // the first frame has nothing to track
  RelativeMotion motion;      // from the previous processed frame to this one
};

class StereoFrontend {
 public:
  virtual ~StereoFrontend() = default;
  // `T_prev_curr_prior`: the motion prior of the rectified left camera since the previous frame.
  virtual StereoFrameReport process(core::Timestamp t, const GrayImageView& left, const GrayImageView& right,
                                    const RigidTransform& T_prev_curr_prior) = 0;
  // Reads both PNGs, then process(). Errors name the file: unreadable, not an image, or not the
  // calibrated size; the tracker's previous frame is kept, so the next good frame tracks against it.
  virtual core::InitResult<StereoFrameReport> process_files(core::Timestamp t, const std::string& left_png,
                                                            const std::string& right_png,
                                                            const RigidTransform& T_prev_curr_prior) = 0;
  virtual const RectifiedStereo& rectified() const = 0;
  virtual const std::vector<StereoLandmark>& landmarks() const = 0;  // of the last processed frame
};

bool stereo_frontend_available();
core::InitResult<std::unique_ptr<StereoFrontend>> create_stereo_frontend(const StereoRig& rig,
                                                                         const StereoFrontendConfig& config);

}  // namespace strata::estimator::stereo
