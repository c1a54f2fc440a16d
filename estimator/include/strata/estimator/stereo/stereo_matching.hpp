#pragma once
// Stereo matching of one rectified pair, the papers' way: descriptor distance with Lowe's ratio test,
// limited to the epipolar constraint (the same rectified row within max_row_error_px and a positive
// disparity in range), one right feature per left one; then the landmark through the stereo
// observation model's inverse (initialise_landmark_from_stereo) and its reprojection into both raw
// (distorted) images through the calibration. Work buffers are reserved at construction.
#include <cstddef>
#include <vector>

#include "strata/estimator/stereo/camera_model.hpp"
#include "strata/estimator/stereo/feature_set.hpp"

namespace strata::estimator::stereo {

struct StereoMatchConfig {
  double ratio = 0.8;               // best / second-best distance must be below this (Lowe 2004)
  double max_row_error_px = 2.0;    // |v_left - v_right| after rectification
  double min_disparity_px = 1.0;    // 1 px at f = 436 px and 0.11 m is 48 m of depth
  double max_disparity_px = 150.0;  // 0.32 m
  double pixel_sigma_px = 1.0;      // of a feature's position, for the landmark covariance
};

struct StereoLandmark {
  Eigen::Vector3d uvd_px = Eigen::Vector3d::Zero();  // rectified left (u, v) and disparity
  Vec3 p_rect0_m = Vec3::Zero();                     // in the rectified left camera frame
  Mat3 covariance_m2 = Mat3::Zero();                 // of p_rect0_m, from pixel_sigma_px
  std::size_t left = 0, right = 0;                   // feature indices
  double reprojection_error_px = 0.0;                // root mean square over both raw images
};

struct StereoMatchStats {
  std::size_t candidates = 0;      // left features with at least one right feature in their band
  std::size_t ratio_rejected = 0;
  std::size_t duplicate_rejected = 0;  // a right feature claimed by a better left match
  std::size_t matches = 0;
  double reprojection_mean_px = 0.0;  // over every observation (two per match)
  double reprojection_rmse_px = 0.0;
  double reprojection_max_px = 0.0;
};

// Rectified positions of a set's raw features (rect = K_rect R_rect_cam undistort(raw)).
void rectify_features(FeatureSet& features, const PinholeRadtan& camera, const Mat3& R_rect_cam,
                      const StereoCamera& rectified);

class StereoMatcher {
 public:
  StereoMatcher(const StereoRig& rig, const RectifiedStereo& rectified, const StereoMatchConfig& config,
                std::size_t max_features);
  // `left` and `right` must have their rectified positions set. Replaces `landmarks`' contents
  // (reserved for max_features by the caller or here at construction).
  StereoMatchStats match(const FeatureSet& left, const FeatureSet& right, std::vector<StereoLandmark>& landmarks);

 private:
  StereoRig rig_;
  RectifiedStereo rectified_;
  StereoMatchConfig config_;
  RigidTransform T_cam1_cam0_;
  std::vector<std::size_t> right_by_row_;  // right features sorted by rectified v
  std::vector<std::size_t> best_right_;    // per left feature, or npos
  std::vector<double> best_distance_;      // per left feature
  std::vector<std::size_t> claimed_by_;    // per right feature: the left feature with the best distance
};

}  // namespace strata::estimator::stereo
